// SPDX-License-Identifier: GPL-3.0-or-later
#include "Bindings.h"

namespace rimu::python {
void bindWeights(pybind11::module_&) {}
}  // namespace rimu::python
