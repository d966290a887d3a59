// The coefficient type of the table methods in the scheme registry
// (schemes.hpp): "table" (2-D motion table) and "table-curve" (normalised
// curve with the z lookup), each with the paper's superposition of gravity
// (eqs. 15-16) or, "-strang", a symmetric (Strang) splitting of it. The
// tables themselves come with Options::tables.
#pragma once

namespace demlab::dem {
struct TableMethod {
    bool curve = false;  // true: the normalised curve (table-curve, table-curve-strang)
    bool strang = false; // true: half a gravity kick before and after the table step
};
} // namespace demlab::dem
