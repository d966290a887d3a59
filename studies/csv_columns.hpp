// A CSV table's columns named once: each column is its header name and the
// accessor that writes its field, so the header and the rows cannot drift
// apart (the study writers: danby, stability, tradeoff, zhang-whiten).
#pragma once
#include <fmt/core.h>

#include <functional>
#include <string>
#include <vector>

namespace demlab::studies {

template <class Row>
struct CsvColumn {
    const char* name;
    std::function<std::string(const Row&)> field; // the field as written (quoted where needed)
};
template <class Row>
using CsvColumns = std::vector<CsvColumn<Row>>;

/// "name1,name2,...\n"
template <class Row>
std::string csv_header(const CsvColumns<Row>& cols) {
    std::string s;
    for (const auto& c : cols)
        s += (s.empty() ? "" : ",") + std::string(c.name);
    return s + "\n";
}

/// "field1,field2,...\n" for one row.
template <class Row>
std::string csv_row(const CsvColumns<Row>& cols, const Row& row) {
    std::string s;
    for (std::size_t i = 0; i < cols.size(); ++i)
        s += (i == 0 ? "" : ",") + cols[i].field(row);
    return s + "\n";
}

/// An integer field as fmt's "{}" writes it.
template <class I>
std::string int_field(I i) {
    return fmt::format("{}", i);
}

} // namespace demlab::studies
