// Bad command-line input, command by command: a value of the wrong type, out
// of range, not a number, a missing file, a folder where a file is expected,
// an unknown name. Every case must exit 2 with a message that names the flag
// (or file) and what was expected, and must leave no output behind.
#include "bad_input.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using demlab::test::BadInput;
using demlab::test::expect_bad_input;

namespace {
// `{scene}` a small valid scene, `{dir}` a folder where a file is expected,
// `{out}` the output path the command must not create.
const std::string scene = "{scene}";
} // namespace

TEST_CASE("bad flags: run") {
    const std::string run = "run " + scene + " -o {out} ";
    expect_bad_input({
        {run + "--method rk4 --dt abc", {"--dt", "abc", "a number"}},
        {run + "--method rk4 --dt -1", {"--dt", "> 0", "-1"}},
        {run + "--method rk4 --dt 0", {"--dt", "> 0", "got 0"}},
        {run + "--method rk4 --dt nan", {"--dt", "> 0", "nan"}},
        {run + "--method rk4 --dt inf", {"--dt", "> 0", "inf"}},
        {run + "--method rk4 --dt 1", {"--dt", "exceeds the scene's end_time"}},
        {run + "--method nosuch --dt 1e-5", {"--method", "unknown method \"nosuch\"", "valid:"}},
        {run + "--method rk4", {"--dt", "required"}},
        {run + "--method rk4 --dt 1e-5 --sample -1", {"--sample", "> 0", "-1"}},
        {run + "--method rk4 --dt 1e-5 --sample nan", {"--sample", "nan"}},
        {run + "--method bd2 --dt 1e-5 --newton-tol 2", {"--newton-tol", "(0, 1)", "2"}},
        {run + "--method bd2 --dt 1e-5 --newton-max-iter 0", {"--newton-max-iter", "at least 1"}},
        {run + "--method bd2 --dt 1e-5 --newton-max-iter 1.5",
         {"--newton-max-iter", "1.5", "an integer"}},
        {run + "--method ab2 --dt 1e-5 --startup bogus", {"--startup", "bogus", "rk4"}},
        {run + "--method ab2 --dt 1e-5 --restart bogus", {"--restart", "bogus", "contact-change"}},
        {run + "--method gear --dt 1e-5 --gear-variant bogus", {"--gear-variant", "bogus"}},
        {run + "--method rk4 --dt 1e-5 --table {dir}",
         {"--table", "only for --method table or table-curve"}},
        {run + "--method rk4 --dt 1e-5 --reference {missing}",
         {"{missing}", "summary.json", "cannot read", "expected a solver output folder"}},
        {run + "--method rk4 --dt 1e-5 --reference {scene}", {"{scene}", "summary.json"}},
        {"run {missing} -o {out} --method rk4 --dt 1e-5", {"{missing}", "no such scene file"}},
        {"run {dir} -o {out} --method rk4 --dt 1e-5", {"{dir}", "expected a TOML file"}},
    });
}

TEST_CASE("bad flags: reference") {
    const std::string ref = "reference " + scene + " -o {out} ";
    expect_bad_input({
        {ref + "--rtol abc", {"--rtol", "abc", "a number"}},
        {ref + "--rtol 0", {"--rtol", "(0, 0.001]", "got 0"}},
        {ref + "--rtol 1", {"--rtol", "(0, 0.001]", "got 1"}},
        {ref + "--rtol nan", {"--rtol", "(0, 0.001]", "nan"}},
        {ref + "--atol -1", {"--atol", "> 0", "-1"}},
        {ref + "--atol inf", {"--atol", "> 0", "inf"}},
        {ref + "--method rk4", {"--method", "rk4", "adams"}},
        {ref + "--sample -1", {"--sample", "-1"}},
        {ref + "--sample nan", {"--sample", "nan"}},
        {ref + "--sample 10", {"--sample", "exceeds the scene's end_time"}},
        {"reference {missing} -o {out}", {"{missing}", "no such scene file"}},
        {ref + "--trajectory csv", {"--trajectory", "only for many-body scenes"}},
        {ref + "--trajectory bogus", {"--trajectory", "bogus"}},
        {"reference {dir} -o {out}", {"{dir}", "expected a TOML file"}},
    });
}

TEST_CASE("bad flags: table build and table show") {
    const std::string law = "table build --law hertz --k 1e5 -o {out} ";
    const std::string mass = "--mass 0.004 ", vmax = "--vmax 5 ";
    expect_bad_input({
        {"table build --law nosuch --k 1 --mass 1 --dt 1e-5 --vmax 1 -o {out}",
         {"--law", "unknown law \"nosuch\"", "valid:"}},
        {"table build --law hertz --k abc --mass 1 --dt 1e-5 --vmax 1 -o {out}",
         {"--k", "abc", "a number"}},
        {"table build --law hertz --k -1 --mass 1 --dt 1e-5 --vmax 1 -o {out}",
         {"--k", "-1", "expected > 0"}},
        {"table build --law hertz --k nan --mass 1 --dt 1e-5 --vmax 1 -o {out}",
         {"--k", "nan", "expected > 0"}},
        {"table build --law hertz --mass 1 --dt 1e-5 --vmax 1 -o {out}", {"--k", "needs it"}},
        {"table build --law hertz --k 1 --c 1 --mass 1 --dt 1e-5 --vmax 1 -o {out}",
         {"--c", "law hertz has no parameter c"}},
        {law + mass + vmax + "--dt 0", {"--dt", "> 0"}},
        {law + mass + vmax + "--dt -1", {"--dt", "> 0", "-1"}},
        {law + mass + vmax + "--dt nan", {"--dt", "> 0", "nan"}},
        {law + vmax + "--dt 1e-5 --mass 0", {"--mass", "> 0", "0"}},
        {law + vmax + "--dt 1e-5 --mass inf", {"--mass", "> 0", "inf"}},
        {law + mass + vmax + "--dt 1e-5 --end sometimes",
         {"--end", "overlap or force", "sometimes"}},
        {law + mass + vmax + "--dt 1e-5 --accuracy 0", {"--accuracy", "(0, 1)", "got 0"}},
        {law + mass + vmax + "--dt 1e-5 --accuracy nan", {"--accuracy", "(0, 1)", "nan"}},
        {law + mass + vmax + "--dt 1e-5 --grid-dx -1", {"--grid-dx", "> 0", "-1"}},
        {law + mass + vmax + "--dt 1e-5 --grid-dv nan", {"--grid-dv", "> 0", "nan"}},
        {law + mass + vmax + "--dt 1e-5 --grid-dx 1e-300", {"grid spacing", "more than the cap"}},
        {law + mass + "--dt 1e-5 --vmax -1", {"--vmax", "> 0", "-1"}},
        {"table build --law hertz --k 1e5 --mass 0.004 --dt 1e-5 -o {out}",
         {"--vmax", "is needed"}},
        {"table build --scene " + scene + " --law hertz --dt 1e-5 -o {out}",
         {"either --law", "or --scene"}},
        {"table build --scene " + scene + " --contact p-nobody --dt 1e-5 -o {out}",
         {"--contact", "no contact \"p-nobody\"", "p-q"}},
        {"table build --scene {missing} --dt 1e-5 -o {out}", {"{missing}", "no such scene file"}},
        {"table build --scene {dir} --dt 1e-5 -o {out}", {"{dir}", "expected a TOML file"}},
        {"table show {missing}", {"{missing}", "cannot be opened"}},
        {"table show {dir}", {"{dir}", "is a folder"}},
        {"table show " + scene, {scene, "not a demlab table file"}},
    });
}

TEST_CASE("bad flags: tradeoff and demo") {
    const std::string t = "tradeoff " + scene + " -o {out} --quick ";
    expect_bad_input({
        {t + "--methods nosuch", {"--methods", "nosuch"}},
        {t + "--target-error -1", {"--target-error", "-1"}},
        {t + "--target-error abc", {"--target-error", "abc", "a number"}},
        {t + "--target-error nan", {"--target-error", "nan"}},
        {t + "--measure speed", {"--measure", "speed", "position"}},
        {t + "--repeats 0", {"--repeats", ">= 1"}},
        {t + "--repeats abc", {"--repeats", "abc", "an integer"}},
        {t + "--max-rungs 0", {"--max-rungs", "1 ... 24"}},
        {t + "--threads -1", {"--threads", "-1"}},
        {"tradeoff {missing} -o {out} --quick", {"{missing}", "no such scene file"}},
        {"tradeoff {dir} -o {out} --quick", {"{dir}", "expected a TOML file"}},
        {"demo --scenes {missing} -o {out}", {"{missing}"}},
        {"demo --scenes {scene} -o {out}", {"{scene}"}},
        {"demo --scenes {dir} -o {out} --max-rungs 0", {"--max-rungs", "1 ... 24"}},
        {t + "--measure energy", {"--measure", "energy", "position"}},
        {t + "--at 0.1", {"--at", "only for many-body scenes"}},
        {t + "--sample 0.1", {"--sample", "only for many-body scenes"}},
    });
}

// The many-body trade-off's flags are checked before its reference is solved.
TEST_CASE("bad flags: tradeoff on a many-body scene") {
    const std::string t = "tradeoff {gas} -o {out} ";
    expect_bad_input(
        {
            {t + "--measure nosuch",
             {"--measure", "nosuch", "many-body measure", "position-at-T", "coordination"}},
            {t + "--measure position", {"--measure", "position", "position-at-T"}},
            {t + "--measure energy --at 0.001", {"--at", "only with --measure position-at-T"}},
            {t + "--at 1", {"--at", "end_time", "got 1"}},
            {t + "--sample 0", {"--sample", "got 0"}},
            {t + "--sample 1", {"--sample", "end_time", "got 1"}},
            {t + "--table-accuracy 1", {"--table-accuracy", "[1e-9, 0.1]", "got 1"}},
            {t + "--target-error -1", {"--target-error", "-1"}},
        },
        {{"{gas}", demlab::test::source_path("tests/data/many/score_gas8.toml")}});
}

// `advise`: the target must be a finite number > 0 and reachable within the
// ladder (the message says the best reachable error and its cost); a scene
// with no contacts has nothing to advise.
TEST_CASE("bad flags: advise") {
    const std::string a = "advise " + scene + " -o {out} --methods verlet,rk4 ";
    expect_bad_input(
        {
            {a + "--target-error -1", {"--target-error", "> 0", "-1"}},
            {a + "--target-error 0", {"--target-error", "> 0", "got 0"}},
            {a + "--target-error nan", {"--target-error", "> 0", "nan"}},
            {a + "--target-error inf", {"--target-error", "finite", "inf"}},
            {a + "--target-error abc", {"--target-error", "abc", "a number"}},
            {a + "--target-error 1e-12 --max-steps-per-contact 16",
             {"--target-error 1e-12", "no method reaches it", "best reachable", "evaluations"}},
            {a + "--measure speed", {"--measure", "speed", "contact"}},
            {"advise " + scene + " -o {out} --methods nosuch", {"--methods", "nosuch"}},
            {a + "--pilot-budget -1", {"--pilot-budget", ">= 0", "-1"}},
            {a + "--pilot-budget nan", {"--pilot-budget", "nan"}},
            {a + "--max-steps-per-contact 2", {"--max-steps-per-contact", "[4, 1e+06]", "2"}},
            {a + "--rayleigh-fraction 0", {"--rayleigh-fraction", "(0, 1]", "0"}},
            {a + "--hertz-fraction 2", {"--hertz-fraction", "(0, 1]", "2"}},
            {a + "--poisson-ratio 0.7", {"--poisson-ratio", "(-1, 0.5)", "0.7"}},
            {a + "--threads 5000", {"--threads", "5000", "1024"}},
            {"advise {nocontacts} -o {out}", {"{nocontacts}", "[[contact]]", "no contacts"}},
            {"advise {missing} -o {out}", {"{missing}", "no such scene file"}},
            {"advise {dir} -o {out}", {"{dir}", "expected a TOML file"}},
        },
        {{"{nocontacts}", demlab::test::source_path("tests/data/no_contacts.toml")},
         {"{gas}", demlab::test::source_path("tests/data/many/small_gas.toml")}});
}

TEST_CASE("bad flags: regress and scene check") {
    const std::string rec = "regress record " + scene + " -o {out} --no-cache ";
    expect_bad_input({
        {rec + "--method rk4 --dt abc", {"--dt", "abc", "a number"}},
        {rec + "--method rk4 --dt 0", {"--dt", "> 0"}},
        {rec + "--method rk4 --dt nan", {"--dt", "> 0"}},
        {rec + "--method nosuch --dt 1e-5", {"nosuch", "unknown method"}},
        {rec + "--method rk4 --dt 1e-5 --rtol 2", {"--rtol", "(0, 1)"}},
        {rec + "--method rk4 --dt 1e-5 --tolerance -1", {"--tolerance", ">= 0"}},
        {rec + "--method rk4 --dt 1e-5 --tolerance nan", {"--tolerance", ">= 0"}},
        {"regress record {missing} -o {out} --method rk4 --dt 1e-5",
         {"{missing}", "no such scene file"}},
        {"regress check {missing} --junit {out}", {"{missing}"}},
        {"regress check {dir} --junit {out}", {"{dir}", "no such golden file"}},
        {"regress check {scene} --junit {out}", {"{scene}"}},
        {"regress check {missing} --jobs 0 --junit {out}", {"--jobs", "at least 1"}},
        {"regress check {missing} --jobs -1 --junit {out}", {"--jobs", "-1"}},
        {"regress check {missing} --jobs abc --junit {out}", {"--jobs", "abc"}},
        {"scene check {missing}", {"{missing}", "no such scene file"}},
        {"scene check {dir}", {"{dir}", "expected a TOML file"}},
    });
}

TEST_CASE("bad flags: study danby") {
    const std::string d = "study danby -o {out} --quick ";
    expect_bad_input({
        {d + "--sweep nosuch", {"--sweep", "nosuch"}},
        {d + "--sweep dt --points -3", {"--points", "-3"}},
        {d + "--sweep dt --points abc", {"--points", "abc", "an integer"}},
        {d + "--sweep dt --threads abc", {"--threads", "abc"}},
        {d + "--sweep nfm --nfm 2", {"--nfm", "[-0.5, 0.5]", "2"}},
        {d + "--sweep nfm --nfm nan", {"--nfm", "nan"}},
        {d + "--sweep dt --beta -1", {"--beta", ">= 0", "-1"}},
        {d + "--sweep dt --startup bogus", {"--startup", "bogus"}},
        {"study danby --check-golden {missing}", {"{missing}"}},
        {"study danby --check-golden {dir}", {"{dir}"}},
    });
}

TEST_CASE("bad flags: study danby names the flag") {
    const std::string d = "study danby -o {out} --quick --sweep dt ";
    expect_bad_input({
        {d + "--newton-tol 0", {"--newton-tol", "0"}},
        {d + "--newton-max-iter 0", {"--newton-max-iter", "0"}},
        {d + "--free-steps -1", {"--free-steps", "-1"}},
        {"study danby --check-golden {dir}", {"is a folder", "golden file"}},
        {"study danby --check-golden {missing}", {"cannot read the golden file"}},
    });
}

// Thread counts above 1024 are refused, not silently changed; ranges print
// their bounds as written (%g), not as CLI11's "0.000000 to 0.100000"; an
// rtol the reference cannot be accurate at is refused.
TEST_CASE("bad flags: thread counts, ranges and tolerances") {
    expect_bad_input({
        {"stability -o {out} --threads 2000", {"--threads", "2000", "at most 1024"}},
        {"tradeoff {scene} -o {out} --quick --threads 5000", {"--threads", "5000", "1024"}},
        {"study danby -o {out} --quick --sweep dt --threads 1025", {"--threads", "1025", "1024"}},
        {"regress check {missing} --jobs 4096 --junit {out}", {"--jobs", "4096", "1024"}},
        {"study zhang-whiten -o {out} --accuracy 0.5",
         {"--accuracy: expected a number in [1e-09, 0.1], got 0.5"}},
        {"study zhang-whiten -o {out} --repeats 0",
         {"--repeats: expected a number in [1, 100], got 0"}},
        {"reference {scene} -o {out} --rtol 0.5", {"--rtol", "(0, 0.001]", "got 0.5"}},
        {"reference {scene} -o {out} --rtol 1e-8",
         {"--rtol 1e-08", "looser than 1e-13", "--inaccuracy warn"}},
    });
}

TEST_CASE("bad flags: study chung-ooi") {
    const std::string c = "study chung-ooi -o {out} ";
    expect_bad_input({
        {c + "--tests 9", {"--tests", "1 to 8", "got 9"}},
        {c + "--tests 0,4", {"--tests", "1 to 8", "got 0"}},
        {c + "--tests abc", {"--tests", "abc"}},
        {c + "--points -3", {"--points", "1 to 1000", "-3"}},
        {c + "--points 5000", {"--points", "1 to 1000", "5000"}},
        {c + "--rtol 1e-3", {"--rtol", "1e-14 to 1e-6", "0.001"}},
        {c + "--rtol nan", {"--rtol", "nan"}},
        {c + "--engine nosuch", {"--engine", "--method nosuch", "not a scheme"}},
        {c + "--engine verlet,bd2", {"--engine", "--method bd2", "backward differences"}},
        {c + "--engine table", {"--engine", "table methods"}},
        {c + "--engine verlet --steps-per-contact 2", {"--steps-per-contact", "4 to 100000", "2"}},
        {c + "--engine verlet --steps-per-contact x", {"--steps-per-contact", "x"}},
        {"study chung-ooi -o {scene}", {"-o", "{scene}"}},
    });
}

TEST_CASE("bad flags: checkpoints and --resume") {
    const std::string run = "run {gas} -o {out} --method verlet --dt 1e-6 ";
    expect_bad_input(
        {
            {"run " + scene + " -o {out} --method verlet --dt 1e-5 --checkpoint-every 1e-3",
             {"--checkpoint-every", "only many-body scenes"}},
            {run + "--checkpoint-every 1e-7", {"--checkpoint-every", "at least --dt", "1e-07"}},
            {run + "--checkpoint-every -1", {"--checkpoint-every", "-1"}},
            {run + "--checkpoint-every nan", {"--checkpoint-every", "nan"}},
            {run + "--checkpoint-every abc", {"--checkpoint-every", "abc"}},
            {run + "--checkpoint-every 1e-5 --reference {dir}",
             {"--reference", "not with --checkpoint-every"}},
            {run + "--sort-every -1", {"--sort-every", "-1"}},
            {run + "--sort-every 2.5", {"--sort-every", "2.5"}},
            {"run --resume {dir}", {"{dir}/checkpoint.bin", "cannot open the checkpoint"}},
            {"run {gas} --resume {dir}", {"SCENE", "not with --resume"}},
            {"run --resume {dir} --dt 1e-5", {"--dt", "not with --resume"}},
            {"run --resume {dir} --vtk", {"--vtk", "not with --resume"}},
            {"run -o {out} --method verlet --dt 1e-6", {"SCENE", "required", "--resume"}},
            {"run {gas} -o {out} --dt 1e-6", {"--method", "required"}},
        },
        {{"{gas}", demlab::test::source_path("tests/data/many/small_gas.toml")}});
}

TEST_CASE("bad flags: the table methods on many-body scenes") {
    const auto gas = [](const char* name) {
        return demlab::test::source_path(std::string("tests/data/many/") + name);
    };
    expect_bad_input(
        {
            {"run {friction} -o {out} --method table --dt 1e-6",
             {"--method table", "frictional", "not served by the table methods"}},
            {"run {friction} -o {out} --method bd2 --dt 1e-6",
             {"--method bd2", "frictional", "Jacobian of the tangential forces"}},
            {"run {friction} -o {out} --method rk4 --dt 1e-6 --checkpoint-every 1e-3",
             {"--checkpoint-every", "frictional", "--method rk4", "does not checkpoint"}},
            {"run {general} -o {out} --method table --dt 1e-6",
             {"[[contact]] rule", "'general'", "impact speed", "negative power"}},
            {"run {general} -o {out} --method table-curve --dt 1e-6",
             {"--method table-curve", "'general'"}},
            {"run {linear} -o {out} --method table-strang --dt 1e-6",
             {"[[contact]] rule", "'linear'", "effective mass", "polydisperse"}},
            {"run {gas} -o {out} --method table --dt 1e-6 --checkpoint-every 1e-3",
             {"--checkpoint-every", "--method table", "does not checkpoint"}},
            {"run {gas} -o {out} --method table --dt 1e-6 --table {scene}",
             {"--table", "many-body", "cache"}},
        },
        {{"{gas}", gas("small_gas.toml")},
         {"{friction}", gas("small_gas_friction.toml")},
         {"{general}", gas("small_gas_general.toml")},
         {"{linear}", gas("small_gas_linear.toml")}});
}
