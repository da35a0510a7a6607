#include "config/param_set.h"

#include "common/error.h"
#include "common/numbers.h"
#include "config/presets.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/strutil.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace inkplay::config {

using OIIO::Strutil::fmt::format;

namespace {
/// Text from a file, fit for a message: control bytes (a NUL would end it) as \xNN,
/// and no more than `limit` bytes of it (a 10 MB line is not echoed whole).
std::string shown(std::string_view text, size_t limit = 120)
{
    std::string out;
    for (size_t i = 0; i < text.size() && i < limit; ++i) {
        const unsigned char c = (unsigned char)text[i];
        out += c < 0x20 || c == 0x7f ? format("\\x{:02x}", c) : std::string(1, char(c));
    }
    if (text.size() > limit)
        out += format("... ({} bytes)", text.size());
    return out;
}
}  // namespace

std::string Diagnostic::str() const
{
    return key.empty() ? format("{}: {}", where, shown(message, 400))
                       : format("{}: {}: {}", where, shown(key), shown(message, 400));
}

ParamSet::ParamSet()
{
    for (const ParamDef& def : param_table()) {
        Entry e{{}, "default"};
        if (!def.default_value.empty()) {
            if (def.type == ParamType::text)
                e.values = {def.default_value};
            else
                for (auto v : OIIO::Strutil::splitsv(def.default_value, ","))
                    e.values.emplace_back(OIIO::Strutil::strip(v));
        }
        m_entries[normalize_key(def.name)] = std::move(e);
    }
}

std::optional<std::string> ParamSet::set(const ParamDef& def, const std::vector<std::string>& values,
                                         const std::string& origin)
{
    if (auto problem = validate(def, values))
        return problem;
    Entry& e = m_entries[normalize_key(def.name)];
    e.values = values;
    if (def.type == ParamType::choice || def.type == ParamType::boolean)
        for (auto& v : e.values)
            v = OIIO::Strutil::lower(v);
    e.origin = origin;
    return std::nullopt;
}

const ParamSet::Entry& ParamSet::entry(const std::string& name) const
{
    auto it = m_entries.find(normalize_key(name));
    if (it == m_entries.end())
        throw Error(ErrorKind::internal, "no parameter named " + name + " in the table");
    return it->second;
}

bool ParamSet::has(const std::string& name) const { return !entry(name).values.empty(); }

double ParamSet::real(const std::string& name) const { return reals(name).at(0); }

std::vector<double> ParamSet::reals(const std::string& name) const
{
    const Entry& e = entry(name);
    if (e.values.empty())
        throw Error(ErrorKind::internal, "parameter " + name + " has no value");
    std::vector<double> out;
    for (const auto& v : e.values)  // (validated when set)
        out.push_back(parse_number(v).value_or(0.0));
    return out;
}

long long ParamSet::integer(const std::string& name) const { return (long long)real(name); }

bool ParamSet::boolean(const std::string& name) const
{
    const std::string v = text(name);
    return v == "1" || v == "true" || v == "yes" || v == "on";
}

std::string ParamSet::text(const std::string& name) const
{
    const Entry& e = entry(name);
    return e.values.empty() ? std::string() : e.values[0];
}

std::string ParamSet::origin(const std::string& name) const { return entry(name).origin; }

std::string ParamSet::written(const std::string& name) const
{
    return OIIO::Strutil::join(entry(name).values, ", ");
}

std::string ParamSet::path(const std::string& name) const
{
    const std::string p = text(name);
    if (p.empty() || base_dir.empty() || OIIO::Filesystem::path_is_absolute(p))
        return p;
    return base_dir + "/" + p;
}

namespace {

bool is_comment(std::string_view line)
{
    return !line.empty() && std::strchr("/*#'|!", line.front()) != nullptr;
}

void apply_line(const std::string& key, const std::vector<std::string>& values, const std::string& where,
                ParamSet& params, std::vector<Diagnostic>& errors, const std::string& origin)
{
    const ParamDef* def = find_param(key);
    const std::string k = normalize_key(key);
    for (const char* kind : {"map", "object", "matte"})  // art direction of a parameter the model takes whole
        if (!def && k.rfind(kind, 0) == 0 && k.size() > std::strlen(kind))
            if (const ParamDef* target = find_param(k.substr(std::strlen(kind)))) {
                if (target->name == "paper")
                    errors.push_back({where, key, "a paper is a preset, not a number: it takes no map; 'object "
                                                  "paper' and 'matte paper' give one inside objects and mattes"});
                else
                    errors.push_back({where, key,
                                      format("{} takes no value per site (no map, object or matte); those that do: {}",
                                             target->name, mappable_names())});
                return;
            }
    if (!def) {
        // (a name of more than 64 characters is no typo of ours: no suggestion, which
        // would cost the edit distance of the whole key to every name)
        auto suggestion = key.size() <= 64 ? suggest_param(key) : std::nullopt;
        errors.push_back({where, key,
                          "unknown parameter" + (suggestion ? "; did you mean '" + *suggestion + "'?" : std::string())});
        return;
    }
    if (auto problem = params.set(*def, values, origin))
        errors.push_back({where, def->name, *problem});
}

/// Splits "key, v1; v2" into the key and its values. A text parameter takes the
/// rest of the line as its one value, so paths may hold commas.
void split_assignment(std::string_view line, std::string_view separators, std::string& key,
                      std::vector<std::string>& values)
{
    const size_t cut = line.find_first_of(separators);
    key = std::string(OIIO::Strutil::strip(line.substr(0, cut)));
    values.clear();
    if (cut == std::string_view::npos)
        return;
    std::string_view rest = line.substr(cut + 1);
    const ParamDef* def = find_param(key);
    if (def && def->type == ParamType::text) {
        values.emplace_back(OIIO::Strutil::strip(rest));
        return;
    }
    std::string field;
    for (char c : rest) {
        if (c == ',' || c == ';') {
            values.emplace_back(OIIO::Strutil::strip(field));
            field.clear();
        } else {
            field += c;
        }
    }
    values.emplace_back(OIIO::Strutil::strip(field));
}

/// A block of per-object or per-matte settings (docs/art-direction.md): `[object hero*]`
/// or `[matte alpha2.A]`, then `waterAmount, 3`, `paper, xuan` ..., up to the next block
/// or `[shot]`. Each line adds its pair to `object <name>` (`matte <name>`).
struct Block {
    std::string kind;  ///< "object" or "matte"
    std::string name;  ///< the pattern or the channel
    std::map<std::string, int> lines;  ///< the parameters set in it, and where
};

/// "[object hero*]" -> a Block; "[shot]" -> none; anything else -> the problem.
std::optional<std::string> open_block(std::string_view inner, std::optional<Block>& block)
{
    inner = OIIO::Strutil::strip(inner);
    if (OIIO::Strutil::iequals(inner, "shot")) {
        block.reset();
        return std::nullopt;
    }
    const size_t space = inner.find_first_of(" \t");
    const std::string kind = OIIO::Strutil::lower(inner.substr(0, space));
    const std::string name(space == std::string_view::npos ? "" : OIIO::Strutil::strip(inner.substr(space)));
    if ((kind != "object" && kind != "matte") || name.empty())
        return format("'[{}]': a block is [object NAME] (Cryptomatte names, wildcards) or [matte CHANNEL]; [shot] "
                      "ends it", inner);
    block = Block{kind, name, {}};
    return std::nullopt;
}

/// Adds pairs to an overrides entry (`object <name>`, `matte <name>`): a block's lines
/// and the one-line forms of the same file add up in the file's order.
std::optional<std::string> add_pairs(const ParamDef& def, const std::vector<std::string>& added,
                                     const std::string& where, ParamSet& params)
{
    std::vector<std::string> pairs = params.values(def.name);
    pairs.insert(pairs.end(), added.begin(), added.end());
    return params.set(def, pairs, where);
}

/// One `parameter, value` line inside a block.
void apply_block_line(Block& block, const std::string& key, const std::vector<std::string>& values, int number,
                      const std::string& where, ParamSet& params, std::vector<Diagnostic>& errors)
{
    const ParamDef* target = find_param(key);
    if (!target || !(target->mappable || target->name == "paper")) {
        errors.push_back({where, key, format("{} inside [{} {}]: only these take a value per {}: {}, paper",
                                             target ? "'" + target->name + "' is not set" : "unknown parameter",
                                             block.kind, block.name, block.kind, mappable_names())});
        return;
    }
    if (auto [it, fresh] = block.lines.emplace(target->name, number); !fresh) {
        errors.push_back({where, target->name, format("set twice in [{} {}]: lines {} and {}", block.kind, block.name,
                                                      it->second, number)});
        return;
    }
    if (values.size() != 1) {
        errors.push_back({where, target->name, format("expected 1 value, found {}", values.size())});
        return;
    }
    if (auto problem = add_pairs(*find_param(block.kind + " " + target->name), {block.name, values[0]}, where, params))
        errors.push_back({where, target->name, format("inside [{} {}]: {}", block.kind, block.name, *problem)});
}

}  // namespace

void read_config_file(const std::string& path, ParamSet& params, std::vector<Diagnostic>& errors)
{
    std::ifstream in(path);
    if (!in) {
        errors.push_back({path, "", format("cannot read: {}", std::strerror(errno))});
        return;
    }
    params.base_dir = OIIO::Filesystem::parent_path(path);
    read_config_text(in, path, params, errors);
}

void read_config_text(std::istream& in, const std::string& path, ParamSet& params, std::vector<Diagnostic>& errors)
{
    std::map<std::string, int> first_line;  // normalised key -> line
    std::optional<Block> block;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0)
            line.erase(0, 3);  // a UTF-8 byte order mark (Windows editors) is not part of the first key
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        const std::string_view stripped = OIIO::Strutil::strip(line);
        if (stripped.empty() || is_comment(stripped))
            continue;
        const std::string where = format("{}:{}", path, number);
        if (stripped.front() == '[') {
            if (stripped.back() != ']')
                errors.push_back(
                    {where, std::string(stripped), "a block's line is [object NAME], [matte CHANNEL] or [shot]"});
            else if (auto problem = open_block(stripped.substr(1, stripped.size() - 2), block))
                errors.push_back({where, "", *problem});
            continue;
        }
        std::string key;
        std::vector<std::string> values;
        split_assignment(stripped, ",;", key, values);
        if (block) {
            apply_block_line(*block, key, values, number, where, params, errors);
            continue;
        }
        const ParamDef* def = find_param(key);
        if (def && def->type == ParamType::records) {  // (each line one more record)
            if (auto problem = add_pairs(*def, values, where, params))
                errors.push_back({where, def->name, *problem});
            continue;
        }
        if (def && def->type == ParamType::overrides && !params.values(def->name).empty()
            && !first_line.count(normalize_key(def->name))) {  // after a block of this file
            first_line.emplace(normalize_key(def->name), number);
            if (auto problem = add_pairs(*def, values, where, params))
                errors.push_back({where, def->name, *problem});
            continue;
        }
        if (def) {
            auto [it, fresh] = first_line.emplace(normalize_key(def->name), number);
            if (!fresh) {
                errors.push_back({where, def->name, format("set twice: lines {} and {}", it->second, number)});
                if (auto problem = validate(*def, values))  // and the second value is checked too
                    errors.push_back({where, def->name, *problem});
                continue;
            }
        }
        apply_line(key, values, where, params, errors, where);
    }
    if (in.bad())
        errors.push_back({path, "", format("read error: {}", std::strerror(errno))});
}

void apply_override(const std::string& assignment, ParamSet& params, std::vector<Diagnostic>& errors)
{
    std::string key;
    std::vector<std::string> values;
    if (assignment.find('=') == std::string::npos) {
        errors.push_back({"--set", assignment, "expected key=value"});
        return;
    }
    split_assignment(assignment, "=", key, values);
    if (const ParamDef* def = find_param(key); def && def->type == ParamType::records) {
        if (auto problem = add_pairs(*def, values, "--set", params))  // (each --set one more record)
            errors.push_back({"--set", def->name, *problem});
        return;
    }
    apply_line(key, values, "--set", params, errors, "--set");
}

void throw_if_errors(const std::vector<Diagnostic>& errors)
{
    if (errors.empty())
        return;
    std::string message;
    for (const auto& d : errors) {
        if (!message.empty())
            message += '\n';
        message += d.str();
    }
    throw Error(ErrorKind::config, message);
}

ParamSet resolve_params(const std::string& config_file, const std::vector<std::string>& sets)
{
    ParamSet params;
    std::vector<Diagnostic> errors;
    if (!config_file.empty())
        read_config_file(config_file, params, errors);
    for (const auto& s : sets)
        apply_override(s, params, errors);
    throw_if_errors(errors);
    apply_presets(params);
    return params;
}

}  // namespace inkplay::config
