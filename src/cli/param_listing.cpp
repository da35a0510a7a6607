#include "cli/param_listing.h"

#include "art/direction.h"
#include "config/presets.h"
#include "sim/pigment/pigments.h"

#include <OpenImageIO/strutil.h>

#include <string>

namespace inkplay::cli {

using OIIO::Strutil::fmt::format;

void print_param_table(std::FILE* out)
{
    const auto& table = config::param_table();
    std::fprintf(out, "InkPlay config file syntax (thesis 4.2.2): one parameter per line, values separated\n"
                      "by commas or semicolons; names ignore case, spaces, tabs and underscores; lines\n"
                      "starting with / * # ' | ! are comments. %zu parameters:\n",
                 table.size());
    std::string group;
    for (const auto& def : table) {
        if (def.group != group) {
            group = def.group;
            std::fprintf(out, "\n%s\n", group.c_str());
        }
        const std::string range = config::describe_range(def);
        std::fprintf(out, "  %-40s default: %s%s%s\n      %s\n", config::describe_syntax(def).c_str(),
                     def.default_value.empty() ? "(unset)" : def.default_value.c_str(),
                     range.empty() ? "" : "   range: ", range.c_str(), def.description.c_str());
        if (!def.why_default.empty())
            std::fprintf(out, "      default because: %s\n", def.why_default.c_str());
        if (def.mappable)
            std::fprintf(out, "      per site: takes a map, and values per object and matte (map/object/matte %s)\n",
                         def.name.c_str());
        else if (config::find_param("object " + def.name))
            std::fprintf(out, "      per object: values per object and matte (object/matte %s), blended by coverage\n",
                         def.name.c_str());
    }
    for (const auto& family : config::preset_families()) {
        std::fprintf(out, "\n%s: each sets these where nobody else did\n", family.title.c_str());
        for (const auto& preset : family.presets) {
            std::string values;
            for (const auto& [key, value] : preset.values)
                values += (values.empty() ? "" : ", ") + key + "=" + value;
            std::fprintf(out, "  %-14s %s\n                 %s\n", preset.name.c_str(), preset.description.c_str(),
                         values.empty() ? "(nothing: the table's defaults)" : values.c_str());
        }
    }
    std::fprintf(out, "\nPigment library (for pigments; docs/pigments.md): Curtis et al. 1997's, then InkPlay's dyes\n"
                      "  %-20s %-20s %-22s %7s %8s %11s\n",
                 "name", "K (R G B)", "S (R G B)", "density", "staining", "granularity");
    for (const sim::Pigment& p : sim::published_pigments())
        std::fprintf(out, "  %-20s %-20s %-22s %7g %8g %11g\n", p.name.c_str(),
                     format("{:g} {:g} {:g}", p.k[0], p.k[1], p.k[2]).c_str(),
                     format("{:g} {:g} {:g}", p.s[0], p.s[1], p.s[2]).c_str(), double(p.density), double(p.staining),
                     double(p.granularity));
}

void print_resolved(const config::ParamSet& params, std::FILE* out)
{
    for (const auto& def : config::param_table()) {
        const bool directs = def.type == config::ParamType::map || def.type == config::ParamType::overrides;
        if (directs && !params.has(def.name))
            continue;  // (fifteen unset lines would hide the ones that are set)
        const std::string value = params.has(def.name) ? params.written(def.name) : "(unset)";
        std::fprintf(out, "%-20s = %-28s (%s)\n", def.name.c_str(), value.c_str(), params.origin(def.name).c_str());
    }
    for (const std::string& line : art::direction_of(params).describe())
        std::fprintf(out, "art direction: %s\n", line.c_str());
}

}  // namespace inkplay::cli
