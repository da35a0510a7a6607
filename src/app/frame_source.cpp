#include "app/frame_source.h"

#include "app/ink_params.h"

namespace inkplay::app {

FrameSource::FrameSource(const config::ParamSet& params, const color::ColorPipeline& colour)
    : m_colour(colour), m_input_space(params.text("inputColorSpace")), m_rules(stamp_rules(params))
{
    m_read.layer = params.text("inputLayer");
    m_read.part = int(params.integer("inputPart"));
}

sim::FramePixels FrameSource::read(const std::string& path, int width, int height) const
{
    io::ReadOptions options = m_read;
    options.width = width;
    options.height = height;
    io::RawFrame raw = io::read_frame(path, options);
    // Pigments are mixed in the display-referred working space (thesis eq. 5-6).
    const std::string from = m_colour.space_for(m_input_space, path);
    m_colour.convert({&raw.rgb[0], &raw.rgb[1], &raw.rgb[2]}, from, m_colour.working_space());
    sim::FramePixels pixels;
    pixels.rgb = std::move(raw.rgb);
    pixels.alpha = std::move(raw.alpha);
    pixels.water = std::move(raw.water);
    pixels.glue = std::move(raw.glue);
    return pixels;
}

sim::Stamp FrameSource::stamp(const sim::FramePixels& pixels) const { return sim::build_stamp(pixels, m_rules); }

}  // namespace inkplay::app
