// libFuzzer target: any bytes as a config file and as --set overrides. The parser
// must report problems as diagnostics, never crash or hang.

#include "config/param_set.h"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace inkplay::config;
    const std::string text(reinterpret_cast<const char*>(data), size);
    ParamSet params;
    std::vector<Diagnostic> errors;
    std::istringstream in(text);
    read_config_text(in, "fuzz.txt", params, errors);
    apply_override(text.substr(0, text.find('\n')), params, errors);
    for (const auto& d : errors)
        (void)d.str();
    for (const auto& def : param_table())  // every value that passed validation reads back
        if (params.has(def.name) && def.type != ParamType::text && def.type != ParamType::choice
            && def.type != ParamType::boolean)
            (void)params.reals(def.name);
    return 0;
}
