# One library per layer; arrows point downwards only (docs/architecture.md).

add_library(inkplay_common STATIC common/error.cpp)
target_include_directories(inkplay_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# image/: planes of pixels, the parallel loop over them, pixel operations. Standard
# library and TBB only: what sim/, color/, io/ and the hosts share.
add_library(inkplay_image STATIC image/plane.cpp image/parallel.cpp image/pixels.cpp image/subsite_shift.cpp)
target_link_libraries(inkplay_image PUBLIC inkplay_common TBB::tbb)
# The ThreadSanitizer stage runs the loops on std::threads (image/parallel.h).
option(INKPLAY_STD_THREADS "run the parallel loops on std::threads instead of TBB (for ThreadSanitizer)" OFF)
if(INKPLAY_STD_THREADS)
  target_compile_definitions(inkplay_image PRIVATE INKPLAY_STD_THREADS)
endif()

# sim/: the ink model. Standard library, TBB and image/ only.
add_library(inkplay_sim STATIC
  # the model's face: the state, a frame's stamp, the simulation, the render
  sim/state.cpp sim/stamp.cpp sim/simulation.cpp sim/render.cpp sim/site_params.cpp sim/plane_sums.cpp
  # step/: the phases of a step, plain (the reference) and fast/ (the same bits)
  sim/step/deposit.cpp sim/step/seep.cpp sim/step/blocking.cpp sim/step/collide.cpp sim/step/stream.cpp
  sim/step/macroscopic.cpp sim/step/edge_band.cpp sim/step/transport.cpp sim/step/fixture.cpp sim/step/traffic.cpp
  sim/step/fast/blocking.cpp sim/step/fast/collide.cpp sim/step/fast/deposit.cpp sim/step/fast/seep.cpp
  sim/step/fast/stream.cpp sim/step/fast/macroscopic.cpp
  # paper/: the generated paper, and papers blended over it inside objects
  sim/paper/paper.cpp sim/paper/paper_blend.cpp
  # pigment/: a palette's pigments, Kubelka-Munk, the colour fit, their exchange with the paper
  sim/pigment/pigments.cpp sim/pigment/palette_fit.cpp sim/pigment/pigment_exchange.cpp
  # follow/: moving shots: the carry, the carried paper, the warp
  sim/follow/carry.cpp sim/follow/carried_paper.cpp sim/follow/lag.cpp sim/follow/warp.cpp)
# The kernels are written as selects. Two flags that change no value let the compiler
# turn them into blends and vectorise: -fno-trapping-math (we never trap on FP
# exceptions) and -fno-math-errno (sqrt is IEEE-exact either way; only errno differs).
target_compile_options(inkplay_sim PRIVATE -fno-trapping-math -fno-math-errno)
target_link_libraries(inkplay_sim PUBLIC inkplay_image)

# config/: the parameter table and the thesis config-file parser.
add_library(inkplay_config STATIC config/param_table.cpp config/param_set.cpp config/presets.cpp)
target_link_libraries(inkplay_config PUBLIC inkplay_common OpenImageIO::OpenImageIO_Util)

# color/: OpenColorIO.
add_library(inkplay_color STATIC color/color_pipeline.cpp)
target_link_libraries(inkplay_color PUBLIC inkplay_image PkgConfig::OCIO)

# io/: OpenImageIO: sequences, frames in and out, textures; checkpoints of the model's state.
add_library(inkplay_io STATIC io/sequence.cpp io/exr_header_check.cpp io/frame_reader.cpp io/frame_writer.cpp io/half_pixels.cpp io/textures.cpp
  io/checkpoint.cpp io/output_lock.cpp io/checked_file_output.cpp)
target_link_libraries(inkplay_io PUBLIC inkplay_sim OpenImageIO::OpenImageIO)

# motion/: renderers' motion vectors, decoded, and what carries a moving shot's paper.
add_library(inkplay_motion STATIC motion/convention.cpp motion/vectors.cpp)
target_link_libraries(inkplay_motion PUBLIC inkplay_config inkplay_sim)

# art/: art direction: parameter maps, Cryptomatte mattes, per-object values.
add_library(inkplay_art STATIC art/cryptomatte.cpp art/direction.cpp)
target_link_libraries(inkplay_art PUBLIC inkplay_config inkplay_sim OpenImageIO::OpenImageIO_Util)

# app/: what every host shares (the CLI, Python, frei0r): a shot (parameters -> paper ->
# simulation -> stamps -> render, checkpoints), the ink parameters, frames read and
# rendered.
add_library(inkplay_app STATIC
  app/ink_params.cpp app/shot.cpp app/shot_checkpoint.cpp app/paper_setup.cpp app/frame_source.cpp app/frame_sink.cpp)
target_link_libraries(inkplay_app PUBLIC inkplay_config inkplay_color inkplay_io inkplay_motion inkplay_art)
target_compile_definitions(inkplay_app PUBLIC INKPLAY_VERSION="${PROJECT_VERSION}")

# run/: what only the command line's run uses (namespace app, its other half): the frame
# loop, read-ahead, the writer thread, the reporter, the keyboard and thumbnails, the
# memory estimate, signals, the CPU affinity.
add_library(inkplay_run STATIC
  run/frame_loop.cpp run/frame_read_ahead.cpp run/frame_writer_thread.cpp run/reporter.cpp run/interrupt.cpp
  run/keyboard.cpp run/thumbnail.cpp run/memory_estimate.cpp run/cpu_affinity.cpp)
target_link_libraries(inkplay_run PUBLIC inkplay_app)

# cli/: the inkplay executable, at the top of the build tree beside ocio/.
add_executable(inkplay cli/main.cpp cli/options.cpp cli/param_listing.cpp)
target_link_libraries(inkplay PRIVATE inkplay_run)
set_target_properties(inkplay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
configure_file(${PROJECT_SOURCE_DIR}/ocio/config.ocio ${PROJECT_BINARY_DIR}/ocio/config.ocio COPYONLY)
