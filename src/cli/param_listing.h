#pragma once
/// \file param_listing.h
/// `inkplay -c` and `inkplay --check`, both generated from the parameter table.

#include "config/param_set.h"

#include <cstdio>

namespace inkplay::cli {

/// Every parameter with its syntax, default, allowed range and description.
void print_param_table(std::FILE* out);
/// Every parameter's resolved value and where it came from.
void print_resolved(const config::ParamSet& params, std::FILE* out);

}  // namespace inkplay::cli
