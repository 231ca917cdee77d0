# Module graph (lower modules never include higher ones):
#   core, geometry -> link, features, nn -> io -> rules -> sim, agent -> team -> pipeline ;
#   stats -> game (sim + pipeline) ; view -> label ; train ; core -> net (sockets, wire
#   codecs) ; net, team, vision -> host (no physics) ; net, game -> serve
# rules: the game's rules on plain state that several modules share (the referee and its
# placements, readiness, stoppages, R and O, model outputs, the teacher); see
# lib/include/soty/rules/. link: the radio link both ways (3-byte commands, the robots'
# firmware, the league's hardware). pipeline: the frame loop every runner shares (Box2D-free).
# stats: Student's t, score statistics and tables, JSON (nlohmann-json). host: the match host
# (docs/host.md).
#   io -> vision (camera, colour classes, detector, renderer)
# DEPS are the only modules whose headers a module may include: the `walls` test
# (cmake/CheckWalls.cmake) reads them back from the targets and fails on any other include.
configure_file(include/soty/core/version.hpp.in
               ${PROJECT_BINARY_DIR}/lib/include/soty/core/version.hpp @ONLY)

# net's wire formats: the project's own .proto files (written from the protocol facts in
# docs/host.md), compiled by Debian's protoc at build time into a library without the
# project's warnings (generated code); no protobuf type crosses a soty header.
find_package(Protobuf REQUIRED)
add_library(soty_net_proto STATIC)
protobuf_generate(TARGET soty_net_proto LANGUAGE cpp APPEND_PATH
                  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/src/net/proto/firasim.proto
                         ${CMAKE_CURRENT_SOURCE_DIR}/src/net/proto/vssref.proto
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/net_proto)
# The generated headers are for net's sources only; an installed soty ships no protobuf header.
target_include_directories(soty_net_proto SYSTEM PUBLIC
                           $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/net_proto>)
target_link_libraries(soty_net_proto PUBLIC protobuf::libprotobuf)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/net_proto)
soty_module(core LIBS Threads::Threads)
soty_module(geometry DEPS soty_core)
soty_module(link DEPS soty_geometry soty_core)
soty_module(features DEPS soty_geometry)
soty_module(nn DEPS soty_core LIBS Eigen3::Eigen)
soty_module(io DEPS soty_geometry soty_nn soty_features PRIVATE_LIBS hdf5::hdf5 ZLIB::ZLIB)
soty_module(sim DEPS soty_geometry soty_link soty_features PRIVATE_LIBS box2d::box2d)
soty_module(rules DEPS soty_features soty_io soty_nn)
soty_module(agent DEPS soty_features soty_nn soty_link soty_rules)
soty_module(stats DEPS soty_core LIBS nlohmann_json::nlohmann_json)
# team: a team's controller (K robots) and its team play (issue 14).
soty_module(team DEPS soty_agent soty_features soty_geometry soty_rules)
# team: the shipped strategies, strategy database and set plays (models/strategies/*.json) are
# compiled in from the files themselves (team_builtin.inc, raw string literals).
set(soty_team_inc "")
foreach(f kStrategiesJson:strategies.json kDatabaseJson:database.json kSetPlaysJson:set-plays.json)
  string(REPLACE ":" ";" pair ${f})
  list(GET pair 0 var)
  list(GET pair 1 file)
  set(src ${PROJECT_SOURCE_DIR}/models/strategies/${file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
  file(READ ${src} text)
  string(APPEND soty_team_inc "inline constexpr std::string_view ${var} = R\"soty(${text})soty\";\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/team_builtin/team_builtin.inc
     CONTENT "${soty_team_inc}" @ONLY)
target_include_directories(soty_team PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/team_builtin)
target_link_libraries(soty_team PRIVATE nlohmann_json::nlohmann_json)
# pipeline: the frame loop every runner shares (source, referee, sensing, controllers, link,
# log); Box2D-free, so the live host runs it without the physics.
soty_module(pipeline DEPS soty_rules soty_agent soty_team soty_io soty_link)
soty_module(game DEPS soty_sim soty_pipeline soty_agent soty_io soty_rules soty_stats soty_team)
soty_module(view DEPS soty_io soty_agent soty_team LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
soty_module(label DEPS soty_view soty_features soty_rules)
soty_module(train DEPS soty_io soty_features soty_nn soty_view soty_rules soty_stats)
soty_module(vision DEPS soty_io LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_highgui)
soty_module(net DEPS soty_core LIBS soty_net_proto)
# host: the live match host (FIRASim, real robots, a camera); links no physics (the walls
# test and tests/walls check that it reaches neither Box2D nor sim). serve: soty's simulator
# behind FIRASim's protocol, its own module over sim and game.
soty_module(host DEPS soty_net soty_pipeline soty_team soty_agent soty_rules soty_link soty_io soty_vision)
soty_module(serve DEPS soty_net soty_game soty_sim soty_rules soty_io)

add_library(soty_lib INTERFACE)
target_link_libraries(soty_lib INTERFACE ${SOTY_MODULES})
set_target_properties(soty_lib PROPERTIES EXPORT_NAME lib)
add_library(soty::lib ALIAS soty_lib)

# nn: -O3; no trapping math, so g++ may vectorise the clamps in the sigmoid's exp; omp simd
# pragmas (no OpenMP runtime); no psabi note for the vector types, which never cross a
# non-inlined call. The kernels alone contract a*b+c into FMA (the one exception to the
# project's -ffp-contract=off): their AVX2 and AVX-512 variants use it, so a model trained
# with one variant differs in the last bits from one trained with another; SOTY_NN_KERNEL
# pins the variant (lib/src/nn/kernels.cpp, docs/development.md "Determinism").
target_compile_options(soty_nn PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fopenmp-simd
                                       -fno-trapping-math -Wno-psabi)
set_source_files_properties(src/nn/kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
