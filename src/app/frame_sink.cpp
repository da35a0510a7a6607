#include "app/frame_sink.h"

#include "app/ink_params.h"
#include "image/pixels.h"

#include "common/error.h"
#include "io/sequence.h"
#include "sim/render.h"

#include <OpenImageIO/strutil.h>

namespace inkplay::app {

namespace {

/// A one-site state laid out as the shot's: what the AOVs are checked and counted on.
sim::State probe_state(const config::ParamSet& params)
{
    sim::State probe(1, 1, app::channels(params));
    if (follows(params))
        probe.carry_along();
    if (app::palette(params))
        probe.layer_washes();  // (as Simulation makes it)
    return probe;
}

}  // namespace

FrameSink::FrameSink(const config::ParamSet& params, const color::ColorPipeline& colour, std::string pattern,
                     std::vector<std::string> aovs)
    : m_colour(colour), m_pattern(std::move(pattern)), m_aovs(std::move(aovs)), m_probe(probe_state(params))
{
    const std::string sample = name_for(0);
    const io::FileFormat format = io::format_of(sample);
    m_options.compression = io::resolve_compression(params.text("compression"), sample);
    m_options.data_type = io::resolve_data_type(params.text("outputDataType"), sample);
    // Compositors expect premultiplied EXR; TIFF keeps the thesis' unassociated alpha.
    m_premultiply = format == io::FileFormat::exr;
    m_options.unassociated_alpha = !m_premultiply;
    m_options.metadata = {{"Software", "InkPlay " INKPLAY_VERSION}};
    if (m_options.compression == "jpeg" && format == io::FileFormat::tiff)
        throw Error(ErrorKind::config, "compression jpeg: OIIO writes JPEG-in-TIFF only for 8-bit RGB, and InkPlay "
                                       "writes RGBA; use lzw or zip for " + sample);
    if (!m_aovs.empty() && format != io::FileFormat::exr)
        throw Error(ErrorKind::usage, "--aov needs EXR output (named layers); " + sample + " is not EXR");
    for (const auto& name : m_aovs)
        (void)sim::aov(m_probe, name);  // throws for an unknown name
    m_output_space = colour.output_space(params.text("outputColorSpace"), sample);
    // Tagged, so that Blender and Nuke read the frames as written.
    m_options.metadata.push_back({"oiio:ColorSpace", m_output_space});  // (OIIO keeps it for TIFF)
    m_options.metadata.push_back({"colorspace", m_output_space});       // the OCIO name, for pipeline tools
    if (format == io::FileFormat::exr)
        m_options.chromaticities = colour.chromaticities_of(m_output_space);
}

int FrameSink::channel_count() const
{
    int n = 4;
    for (const auto& name : m_aovs)
        n += int(sim::aov(m_probe, name).planes.size());
    return n;
}

std::string FrameSink::name_for(int output_number) const { return io::format_frame(m_pattern, output_number); }

FrameSink::Captured FrameSink::capture(const sim::State& state, const sim::InkParams& params,
                                       int output_number) const
{
    Captured frame;
    frame.output_number = output_number;
    frame.step = state.step;
    frame.image = sim::render(state, params);
    size_t planes = 0;
    for (const auto& name : m_aovs)
        planes += sim::aov(state, name, &params).planes.size();
    frame.copies.reserve(planes);  // no reallocation: the layers point into it
    for (const auto& name : m_aovs) {  // AOVs are data: never colour-converted
        sim::Aov layer = sim::aov(state, name, &params);
        for (auto& plane : layer.planes) {
            frame.copies.push_back(*plane);
            plane = &frame.copies.back();
        }
        frame.layers.push_back(std::move(layer));
    }
    return frame;
}

std::string FrameSink::write(Captured frame) const
{
    auto& rgba = frame.image.rgba;
    // The paper's colours are converted as opaque colours, then the ink is separated
    // from the white paper in the output space: over white in a compositor, the
    // written layer gives exactly the rendered colours.
    m_colour.convert({&rgba[0], &rgba[1], &rgba[2]}, m_colour.working_space(), m_output_space);
    image::separate_ink_layer(rgba);
    const image::Plane* alpha = m_premultiply ? &rgba[3] : nullptr;  // premultiplied as it is written
    std::vector<io::OutputChannel> channels = {
        {"R", &rgba[0], alpha}, {"G", &rgba[1], alpha}, {"B", &rgba[2], alpha}, {"A", &rgba[3]}};
    for (const auto& layer : frame.layers)
        for (size_t c = 0; c < layer.planes.size(); ++c)
            channels.push_back({layer.name + "." + layer.channels[c], layer.planes[c]});
    const std::string path = name_for(frame.output_number);
    io::WriteOptions options = m_options;
    options.metadata.push_back({"ImageDescription", "InkPlay step " + std::to_string(frame.step)});
    io::write_frame_atomic(path, channels, options);
    return path;
}

}  // namespace inkplay::app
