#pragma once
/// \file param_table.h
/// The one table of parameters (thesis 4.2.2 and docs/model.md): name, type, arity,
/// default, range, description. Parsing, validation, `-c`, `--check` and `--set` all
/// read it; nothing else defines a parameter.

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace inkplay::config {

/// `map` and `overrides` are art direction's (docs/art-direction.md): a map gives its
/// target parameter a value per site from a channel (source, lo, hi[, from, to]); an
/// overrides entry gives it a value inside mattes (pattern or channel, value, ...).
/// `records`: each line adds one record of `arity` fields, a name and numbers (a
/// config's own pigments), instead of replacing the value.
enum class ParamType { real, integer, boolean, text, choice, map, overrides, records };

struct Range {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_open = false;  ///< min itself is not allowed
    bool max_open = false;
    std::string why;        ///< shown with a range error
};

struct ParamDef {
    std::string name;        ///< canonical spelling, e.g. "tiff_in", "pfBackDistribution"
    ParamType type;
    int arity = 1;           ///< number of values on the line
    std::string default_value;  ///< as written in a config file; empty: unset
    Range range;             ///< numbers only
    std::vector<std::string> choices;  ///< choice only
    std::string group;       ///< section of `inkplay -c`
    std::string description; ///< one line
    std::string why_default; ///< for unpublished values: why this default
    std::vector<std::string> leveled;  ///< choice only: choices that also take a level 1-9, as in zip:3
    /// The model takes this parameter per site (a map, per-object values): the table
    /// then also has "map <name>", "object <name>" and "matte <name>".
    bool mappable = false;
    std::string target;      ///< map and overrides: the parameter they set
};

/// The parameters that take maps, in the table's order.
std::vector<const ParamDef*> mappable_params();
/// Their names, "waterAmount, glueAmount, ..." (for the messages that list them).
std::string mappable_names();

const std::vector<ParamDef>& param_table();

/// Thesis 4.2.2: names are case-insensitive; spaces, tabs and underscores ignored.
std::string normalize_key(std::string_view key);

/// The parameter a spelling names, or nullptr.
const ParamDef* find_param(std::string_view key);

/// The closest known name for a misspelling, if any is close enough.
std::optional<std::string> suggest_param(std::string_view key);

/// Checks one parameter's values; returns the message of the first problem.
std::optional<std::string> validate(const ParamDef& def, const std::vector<std::string>& values);

/// "[0, 1]", "(0, 2)", "> 0" ...
std::string describe_range(const ParamDef& def);
/// "omega, <real>" ...
std::string describe_syntax(const ParamDef& def);

}  // namespace inkplay::config
