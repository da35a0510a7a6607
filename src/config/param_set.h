#pragma once
/// \file param_set.h
/// Resolved parameter values: the table's defaults, then a config file, then
/// command-line overrides. Each value remembers where it came from.

#include "config/param_table.h"

#include <istream>
#include <map>
#include <string>
#include <vector>

namespace inkplay::config {

/// One problem found while reading parameters, printed as `where: key: message`.
struct Diagnostic {
    std::string where;  ///< "config.txt:12" or "--set"
    std::string key;
    std::string message;
    std::string str() const;
};

class ParamSet {
public:
    /// Every parameter at its table default.
    ParamSet();

    /// Validates and stores; returns the problem instead when there is one.
    std::optional<std::string> set(const ParamDef& def, const std::vector<std::string>& values,
                                   const std::string& origin);

    /// False for a parameter without default that nobody set (maskingColourRGB).
    bool has(const std::string& name) const;
    double real(const std::string& name) const;
    std::vector<double> reals(const std::string& name) const;
    long long integer(const std::string& name) const;
    bool boolean(const std::string& name) const;
    std::string text(const std::string& name) const;
    /// The values as given (a map's or an overrides entry's fields); empty: unset.
    const std::vector<std::string>& values(const std::string& name) const { return entry(name).values; }
    /// "default", "config.txt:4" or "--set".
    std::string origin(const std::string& name) const;
    /// The values as they would be written in a config file.
    std::string written(const std::string& name) const;

    /// Folder that relative paths in the config are resolved against ("" = cwd).
    std::string base_dir;
    /// A path parameter resolved against base_dir.
    std::string path(const std::string& name) const;

private:
    struct Entry {
        std::vector<std::string> values;
        std::string origin;
    };
    const Entry& entry(const std::string& name) const;
    std::map<std::string, Entry> m_entries;  // keyed by normalize_key(name)
};

/// Reads a thesis config file (4.2.2) into `params`; problems go to `errors`, all of
/// them in one pass.
void read_config_file(const std::string& path, ParamSet& params, std::vector<Diagnostic>& errors);

/// The same for config text in memory; `name` stands for the file in messages.
void read_config_text(std::istream& text, const std::string& name, ParamSet& params,
                      std::vector<Diagnostic>& errors);

/// Applies one `key=value[,value...]` override from --set.
void apply_override(const std::string& assignment, ParamSet& params, std::vector<Diagnostic>& errors);

/// Throws Error(config) with every diagnostic, one per line, if there are any.
void throw_if_errors(const std::vector<Diagnostic>& errors);

/// Defaults, then `config_file` (if not empty), then each `key=value` of `sets`;
/// every problem of both in one Error(config); then the `paper` preset fills in what
/// none of them set, and so do the motion conventions and the temporal mode (presets.h).
/// The CLI and the host plugins use it.
ParamSet resolve_params(const std::string& config_file, const std::vector<std::string>& sets);

}  // namespace inkplay::config
