# Module graph (lower modules never include higher ones):
#   core, geometry -> link, features, nn -> io -> rules -> sim, agent ; stats -> game ;
#   view -> label ; train ; core -> net (sockets, wire codecs) ; net, game, vision -> host
# rules: the game's rules that several modules share (readiness, stoppages, R and O, model
# outputs, the teacher); see lib/include/soty/rules/. stats: Student's t, score statistics
# and tables, JSON (nlohmann-json). host: the match host (docs/host.md).
#   io -> vision (camera, colour classes, detector, renderer)

# net's wire formats: the project's own .proto files (written from the protocol facts in
# docs/host.md), compiled by Debian's protoc at build time into a library without the
# project's warnings (generated code); no protobuf type crosses a soty header.
find_package(Protobuf REQUIRED)
add_library(soty_net_proto STATIC)
protobuf_generate(TARGET soty_net_proto LANGUAGE cpp APPEND_PATH
                  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/src/net/proto/firasim.proto
                         ${CMAKE_CURRENT_SOURCE_DIR}/src/net/proto/vssref.proto
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/net_proto)
target_include_directories(soty_net_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/net_proto)
target_link_libraries(soty_net_proto PUBLIC protobuf::libprotobuf)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/net_proto)
soty_module(core LIBS Threads::Threads)
soty_module(geometry DEPS soty_core)
soty_module(link DEPS soty_geometry)
soty_module(features DEPS soty_geometry)
soty_module(nn DEPS soty_core LIBS Eigen3::Eigen)
soty_module(io DEPS soty_geometry soty_nn soty_features LIBS hdf5::hdf5)
soty_module(sim DEPS soty_geometry soty_link soty_features LIBS box2d::box2d)
soty_module(rules DEPS soty_features soty_io soty_nn)
soty_module(agent DEPS soty_features soty_nn soty_link soty_rules)
soty_module(stats DEPS soty_core LIBS nlohmann_json::nlohmann_json)
soty_module(game DEPS soty_sim soty_agent soty_io soty_rules soty_stats)
soty_module(view DEPS soty_io LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
soty_module(label DEPS soty_view soty_features soty_rules)
soty_module(train DEPS soty_io soty_features soty_nn soty_view soty_rules soty_stats)
soty_module(vision DEPS soty_io LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_highgui)
soty_module(net DEPS soty_core LIBS soty_net_proto)
soty_module(host DEPS soty_net soty_game soty_rules soty_vision)

add_library(soty_lib INTERFACE)
target_link_libraries(soty_lib INTERFACE ${SOTY_MODULES})
add_library(soty::lib ALIAS soty_lib)

# nn: -O3 and FMA contraction for the kernels; no trapping math, so g++ may vectorise the
# clamps in the sigmoid's exp; omp simd pragmas (no OpenMP runtime); no psabi note for the
# vector types, which never cross a non-inlined call. See lib/src/nn/kernels.cpp.
target_compile_options(soty_nn PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fopenmp-simd
                                       -ffp-contract=fast -fno-trapping-math -Wno-psabi)
# sim and game: no floating-point contraction (FMA), so the golden content hashes hold in every
# build type whatever -march a build adds (docs/simulator.md, tests/game/golden_test.cpp).
target_compile_options(soty_sim PRIVATE -ffp-contract=off)
target_compile_options(soty_game PRIVATE -ffp-contract=off)
