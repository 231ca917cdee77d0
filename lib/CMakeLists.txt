# Module graph (lower modules never include higher ones):
#   core, geometry -> link, features, nn -> io -> rules -> sim, agent -> game ; view -> label ; train
# rules: the game's rules that several modules share (readiness, stoppages, R and O, model
# outputs, the teacher); see lib/include/soty/rules/.
#   io -> vision (camera, colour classes, detector, renderer)
soty_module(core LIBS Threads::Threads)
soty_module(geometry DEPS soty_core)
soty_module(link DEPS soty_geometry)
soty_module(features DEPS soty_geometry)
soty_module(nn DEPS soty_core LIBS Eigen3::Eigen)
soty_module(io DEPS soty_geometry soty_nn soty_features LIBS hdf5::hdf5)
soty_module(sim DEPS soty_geometry soty_link soty_features LIBS box2d::box2d)
soty_module(rules DEPS soty_features soty_io soty_nn)
soty_module(agent DEPS soty_features soty_nn soty_link soty_rules)
soty_module(game DEPS soty_sim soty_agent soty_io soty_rules)
soty_module(view DEPS soty_io LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
soty_module(label DEPS soty_view soty_features soty_rules)
soty_module(train DEPS soty_io soty_features soty_nn soty_view soty_rules)
soty_module(vision DEPS soty_io LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_highgui)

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
