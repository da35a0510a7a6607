#pragma once
/// \file color_pipeline.h
/// OpenColorIO: which config, which colour space a file is in, and conversions of
/// unpremultiplied float RGB planes between spaces.

#include "sim/plane.h"

#include <array>
#include <memory>
#include <string>

namespace inkplay::color {

/// Config resolution: --colorconfig, then $OCIO, then the config shipped with InkPlay.
std::string resolve_config_path(const std::string& explicit_path, const std::string& shipped_path);

class ColorPipeline {
public:
    /// Loads the config; throws Error(config) naming the file when it is not valid.
    explicit ColorPipeline(const std::string& config_path);
    ~ColorPipeline();

    const std::string& config_path() const { return m_path; }

    /// The display-referred space pigments are computed in (thesis eq. 5-6): the role
    /// `inkplay_working`, else `color_picking`, else `texture_paint`.
    const std::string& working_space() const { return m_working; }

    /// The space of a file: the explicit name if given, else the config's file rules
    /// (never OIIO's oiio:ColorSpace guess). Throws Error(config) for an unknown name.
    std::string space_for(const std::string& explicit_space, const std::string& file_path) const;

    /// True for data spaces (raw, non-colour): those are never converted.
    bool is_data(const std::string& space) const;

    /// Converts the three planes in place from one space to another.
    void convert(std::array<sim::Plane*, 3> rgb, const std::string& from, const std::string& to) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::string m_path;
    std::string m_working;
};

}  // namespace inkplay::color
