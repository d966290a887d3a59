// A CSV table named once (studies/csv_columns.hpp): the header and every
// row come from the same column list, in its order.
#include "studies/csv_columns.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace demlab::studies;

TEST_CASE("csv columns: header and rows from one list") {
    struct R {
        std::string name;
        long n;
    };
    const CsvColumns<R> cols = {{"name", [](const R& r) { return r.name; }},
                                {"n", [](const R& r) { return int_field(r.n); }},
                                {"twice", [](const R& r) { return int_field(2 * r.n); }}};
    CHECK(csv_header(cols) == "name,n,twice\n");
    CHECK(csv_row(cols, R{"a", 3}) == "a,3,6\n");
    CHECK(csv_row(cols, R{"", -1}) == ",-1,-2\n");
}
