# GPM Workbench. Targets: gpm_tasks (domain, no GUI/GL/network), gpm_widgets (ImGui
# drawing of domain values), gpm_render (GL contexts, capture, PNG, fonts), gpm_app
# (everything of the executable but main), gpm (the executable), and the tests.
cmake_minimum_required(VERSION 3.25)
project(gpm_workbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(GPM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GPM_UNIT_TESTS_ONLY "Build only gpm_tasks and the unit tests (sanitizer build)" OFF)

if(GPM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(GPM_WARNINGS -Wall -Wextra -Wpedantic)

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(doctest REQUIRED)
# Tokenizer pre-splitting needs Unicode classes (\p{L}) that std::regex lacks.
pkg_check_modules(PCRE2 REQUIRED IMPORTED_TARGET libpcre2-8)

# ---- gpm_tasks: the domain library -------------------------------------------------
file(GLOB_RECURSE GPM_TASKS_SOURCES CONFIGURE_DEPENDS tasks/*.cpp)
add_library(gpm_tasks STATIC ${GPM_TASKS_SOURCES})
target_include_directories(gpm_tasks PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(gpm_tasks PRIVATE ${GPM_WARNINGS})
target_link_libraries(gpm_tasks PUBLIC nlohmann_json::nlohmann_json PRIVATE PkgConfig::PCRE2)
target_compile_definitions(gpm_tasks PUBLIC GPM_VERSION="${PROJECT_VERSION}")

enable_testing()

file(GLOB GPM_UNIT_TEST_SOURCES CONFIGURE_DEPENDS tests/unit/*.cpp)
add_executable(gpm_unit_tests tests/test_main.cpp ${GPM_UNIT_TEST_SOURCES})
target_link_libraries(gpm_unit_tests PRIVATE gpm_tasks doctest::doctest)
target_compile_options(gpm_unit_tests PRIVATE ${GPM_WARNINGS})
target_compile_definitions(gpm_unit_tests PRIVATE
  GPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit COMMAND gpm_unit_tests)
# A test executable exits 77 when checks were skipped for something missing
# (tests/skip.h): CTest says "Skipped"; under CI=true a skip fails instead.
set_tests_properties(unit PROPERTIES SKIP_RETURN_CODE 77)

# ---- fuzzing (scripts/fuzz): libFuzzer targets, clang only -------------------------
# Configured on its own: CC=clang-14 CXX=clang++-14 cmake -DGPM_FUZZ=ON. The domain
# library is instrumented for coverage and built with ASan + UBSan; each target is one
# parser (tests/fuzz/fuzz_NAME.cpp) and a ctest "fuzz_NAME" runs it briefly on its
# checked-in seeds and past crashes (tests/fuzz/corpus/NAME, tests/fuzz/regressions/NAME).
option(GPM_FUZZ "Build the libFuzzer targets (clang)" OFF)
# fuzz_scene links the whole app library, built instrumented: about 15 minutes more
# on 2 cores, so it is built only when asked (GPM_FUZZ_SCENE=1 scripts/fuzz ...).
option(GPM_FUZZ_SCENE "With GPM_FUZZ: also build fuzz_scene (the app library instrumented)" OFF)
if(GPM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GPM_FUZZ needs clang: CC=clang-14 CXX=clang++-14 (Debian packages clang-14 libclang-rt-14-dev)")
  endif()
  set(GPM_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(gpm_tasks PRIVATE ${GPM_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  target_link_options(gpm_tasks PUBLIC -fsanitize=address,undefined)
  set(GPM_FUZZ_SECONDS 5 CACHE STRING "How long each ctest fuzz_NAME fuzzes")
  file(GLOB GPM_FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/fuzz_*.cpp)
  # fuzz_scene links the app library: it is added below, once gpm_app is defined.
  list(FILTER GPM_FUZZ_SOURCES EXCLUDE REGEX ".*/fuzz_scene\\.cpp$")
  foreach(source ${GPM_FUZZ_SOURCES})
    get_filename_component(target ${source} NAME_WE)
    string(REGEX REPLACE "^fuzz_" "" name ${target})
    add_executable(${target} ${source})
    target_compile_options(${target} PRIVATE ${GPM_WARNINGS} ${GPM_FUZZ_FLAGS} -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${target} PRIVATE gpm_tasks)
    add_test(NAME ${target} COMMAND ${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzzer $<TARGET_FILE:${target}>
      ${CMAKE_SOURCE_DIR}/tests/fuzz ${CMAKE_BINARY_DIR}/fuzz-work ${GPM_FUZZ_SECONDS})
  endforeach()
  # The server answer parsers live in app/ but need nothing of it beyond the domain.
  target_sources(fuzz_answer PRIVATE app/models/llm/openai_protocol.cpp)
  # The software rasteriser is plain computation over ImGui's vertex type.
  target_sources(fuzz_raster PRIVATE render/software_raster.cpp)
  target_include_directories(fuzz_raster PRIVATE /usr/include/imgui)
  if(NOT GPM_FUZZ_SCENE)
    return()
  endif()
endif()

if(GPM_UNIT_TESTS_ONLY)
  return()
endif()

# ---- third-party libraries from Debian -----------------------------------------
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
pkg_check_modules(CURL REQUIRED IMPORTED_TARGET libcurl)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(HTTPLIB IMPORTED_TARGET cpp-httplib)
find_package(CLI11 REQUIRED)
find_package(benchmark QUIET)
find_package(Threads REQUIRED)

# Debian ships the ImGui backend sources as documentation; the OpenGL 3 renderer is
# compiled from there with our own loader (see render/imgui_impl_opengl3_build.cpp).
set(IMGUI_BACKEND_SOURCE_DIR /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${IMGUI_BACKEND_SOURCE_DIR}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "imgui_impl_opengl3.cpp not found in ${IMGUI_BACKEND_SOURCE_DIR}: run scripts/setup")
endif()

# ---- gpm_render: GL contexts, capture, PNG, fonts ----------------------------------
file(GLOB GPM_RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp)
add_library(gpm_render STATIC ${GPM_RENDER_SOURCES})
target_include_directories(gpm_render PUBLIC ${CMAKE_SOURCE_DIR}
  PRIVATE ${IMGUI_BACKEND_SOURCE_DIR} /usr/include/imgui/backends)
target_compile_options(gpm_render PRIVATE ${GPM_WARNINGS})
# Never link libGL or libOSMesa: both are opened at run time (docs/ARCHITECTURE.md, platform facts).
target_link_libraries(gpm_render PUBLIC PkgConfig::IMGUI PkgConfig::GLFW PkgConfig::STB PkgConfig::ZLIB ${CMAKE_DL_LIBS})

# ---- gpm_widgets: ImGui drawing of domain values -----------------------------------
file(GLOB GPM_WIDGETS_SOURCES CONFIGURE_DEPENDS widgets/*.cpp)
add_library(gpm_widgets STATIC ${GPM_WIDGETS_SOURCES})
target_compile_options(gpm_widgets PRIVATE ${GPM_WARNINGS})
target_link_libraries(gpm_widgets PUBLIC gpm_tasks PkgConfig::IMGUI)

# ---- gpm_app and gpm ---------------------------------------------------------------
file(GLOB_RECURSE GPM_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
list(FILTER GPM_APP_SOURCES EXCLUDE REGEX ".*/app/main\\.cpp$")
add_library(gpm_app STATIC ${GPM_APP_SOURCES})
target_compile_options(gpm_app PRIVATE ${GPM_WARNINGS})
target_link_libraries(gpm_app PUBLIC gpm_widgets gpm_render gpm_tasks CLI11::CLI11
  PkgConfig::CURL PkgConfig::SQLITE Threads::Threads)
target_compile_definitions(gpm_app PUBLIC GPM_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets")

# ---- fuzzing the scene parser (GPM_FUZZ): it reaches every view's scene section ---
if(GPM_FUZZ)
  foreach(library gpm_app gpm_widgets gpm_render)
    target_compile_options(${library} PRIVATE ${GPM_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  endforeach()
  add_executable(fuzz_scene tests/fuzz/fuzz_scene.cpp)
  target_compile_options(fuzz_scene PRIVATE ${GPM_WARNINGS} ${GPM_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_scene PRIVATE gpm_app)
  add_test(NAME fuzz_scene COMMAND ${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzzer $<TARGET_FILE:fuzz_scene>
    ${CMAKE_SOURCE_DIR}/tests/fuzz ${CMAKE_BINARY_DIR}/fuzz-work ${GPM_FUZZ_SECONDS})
  return()
endif()

add_executable(gpm app/main.cpp)
target_compile_options(gpm PRIVATE ${GPM_WARNINGS})
target_link_libraries(gpm PRIVATE gpm_app)

# ---- tests that need ImGui and GL ---------------------------------------------------
file(GLOB GPM_UI_TEST_SOURCES CONFIGURE_DEPENDS tests/ui/*.cpp tests/golden/*.cpp)
if(GPM_UI_TEST_SOURCES)
  add_executable(gpm_ui_tests tests/test_main.cpp ${GPM_UI_TEST_SOURCES})
  target_link_libraries(gpm_ui_tests PRIVATE gpm_app doctest::doctest)
  target_compile_options(gpm_ui_tests PRIVATE ${GPM_WARNINGS})
  target_compile_definitions(gpm_ui_tests PRIVATE GPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GPM_BINARY_DIR="${CMAKE_BINARY_DIR}" GPM_EXE="$<TARGET_FILE:gpm>")
  add_test(NAME ui COMMAND gpm_ui_tests --test-case-exclude=window*)
  # The real window, on a virtual X server. -noreset: an X server resets when its last
  # client leaves, and a window opened during the reset fails ("Failed to open display"),
  # which a test that closes one window and opens another met on a busy machine.
  find_program(XVFB_RUN xvfb-run REQUIRED)
  add_test(NAME window COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset" $<TARGET_FILE:gpm_ui_tests>
    --test-case=window*)
  # Sweeps from the window store their runs here, never in the user's store.
  # The ui test runs without a display, whatever the machine has, so that its
  # offscreen and "no display" cases are the same everywhere.
  set_tests_properties(ui PROPERTIES
    ENVIRONMENT "GPM_STORE=${CMAKE_BINARY_DIR}/test-store-ui.sqlite;DISPLAY=;WAYLAND_DISPLAY="
    SKIP_RETURN_CODE 77)
  set_tests_properties(window PROPERTIES ENVIRONMENT "GPM_STORE=${CMAKE_BINARY_DIR}/test-store-ui.sqlite"
    SKIP_RETURN_CODE 77)
  # The same UI tests with OSMesa offscreen: the software rasteriser is the default, and
  # the GL paths (atlas uploads, Rebind, a context handed to another thread, frames at
  # another size) must keep working for GPM_OFFSCREEN=osmesa and for the window.
  add_test(NAME ui_osmesa COMMAND gpm_ui_tests --test-case-exclude=window*)
  set_tests_properties(ui_osmesa PROPERTIES
    ENVIRONMENT "GPM_OFFSCREEN=osmesa;GPM_STORE=${CMAKE_BINARY_DIR}/test-store-ui-osmesa.sqlite;DISPLAY=;WAYLAND_DISPLAY="
    SKIP_RETURN_CODE 77)
  # The three write the same scratch folders under the build folder: one at a time.
  set_tests_properties(ui ui_osmesa window PROPERTIES RESOURCE_LOCK ui_scratch)
endif()

file(GLOB GPM_HTTP_TEST_SOURCES CONFIGURE_DEPENDS tests/http/*.cpp)
if(GPM_HTTP_TEST_SOURCES AND HTTPLIB_FOUND)
  add_executable(gpm_http_tests tests/test_main.cpp ${GPM_HTTP_TEST_SOURCES})
  target_link_libraries(gpm_http_tests PRIVATE gpm_app doctest::doctest PkgConfig::HTTPLIB)
  target_compile_options(gpm_http_tests PRIVATE ${GPM_WARNINGS})
  # test_eval_server runs the gpm executable against the loopback server.
  target_compile_definitions(gpm_http_tests PRIVATE GPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GPM_EXE="$<TARGET_FILE:gpm>"
    GPM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(gpm_http_tests gpm)
  add_test(NAME http COMMAND gpm_http_tests)
  set_tests_properties(http PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The experiment store, the sweep runner and `gpm eval arc` / `gpm runs` end to end.
file(GLOB GPM_STORE_TEST_SOURCES CONFIGURE_DEPENDS tests/store/*.cpp)
if(GPM_STORE_TEST_SOURCES)
  add_executable(gpm_store_tests tests/test_main.cpp ${GPM_STORE_TEST_SOURCES})
  target_link_libraries(gpm_store_tests PRIVATE gpm_app doctest::doctest)
  target_compile_options(gpm_store_tests PRIVATE ${GPM_WARNINGS})
  target_compile_definitions(gpm_store_tests PRIVATE GPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GPM_BINARY_DIR="${CMAKE_BINARY_DIR}" GPM_EXE="$<TARGET_FILE:gpm>")
  add_dependencies(gpm_store_tests gpm)
  add_test(NAME store COMMAND gpm_store_tests)
  set_tests_properties(store PROPERTIES SKIP_RETURN_CODE 77)
endif()

# ---- benchmarks (scripts/bench, never CI) ------------------------------------------
file(GLOB GPM_BENCH_SOURCES CONFIGURE_DEPENDS tests/bench/*.cpp)
if(GPM_BENCH_SOURCES AND benchmark_FOUND)
  add_executable(gpm_bench ${GPM_BENCH_SOURCES})
  target_link_libraries(gpm_bench PRIVATE gpm_app benchmark::benchmark)
  target_compile_definitions(gpm_bench PRIVATE GPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GPM_EXE="$<TARGET_FILE:gpm>")
  # Other PNG encoders to compare with ours (BM_PngWrite); scripts/bench installs them.
  pkg_check_modules(BENCH_PNG QUIET IMPORTED_TARGET libpng spng)
  if(BENCH_PNG_FOUND)
    target_link_libraries(gpm_bench PRIVATE PkgConfig::BENCH_PNG)
    target_compile_definitions(gpm_bench PRIVATE GPM_BENCH_OTHER_PNG=1)
  endif()
endif()
