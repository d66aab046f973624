# Tests of sim/render. Binaries that create OpenGL contexts also link
# sim/render/lsan_suppressions.cc, which hides the OSMesa driver's own exit-time
# allocations from LeakSanitizer in the asan preset.
set(lsan_suppressions ${HEXSIM_SOURCE_DIR}/sim/render/lsan_suppressions.cc)
hexsim_gtest(osmesa_context_test SOURCES osmesa_context_test.cc ${lsan_suppressions} LIBS hexsim_render)
hexsim_gtest(png_writer_test SOURCES png_writer_test.cc LIBS hexsim_render)
hexsim_gtest(renderer_test SOURCES renderer_test.cc ${lsan_suppressions} LIBS hexsim_render hexsim_groundstation)
hexsim_gtest(run_log_test SOURCES run_log_test.cc LIBS hexsim_render)
hexsim_gtest(video_writer_test SOURCES video_writer_test.cc LIBS hexsim_render)
hexsim_gtest(recording_test SOURCES recording_test.cc ${lsan_suppressions} LIBS hexsim_render)
