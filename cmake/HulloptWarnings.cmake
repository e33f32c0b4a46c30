# Warnings and sanitizers for our own targets only; third-party headers come in as SYSTEM.
add_library(hullopt_warnings INTERFACE)
target_compile_options(hullopt_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wimplicit-fallthrough -Wmisleading-indentation)
if(HULLOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# hullopt_module(NAME SOURCES... DEPS ...): one library target per module folder.
function(hullopt_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(hullopt_${name} ${ARG_SOURCES})
  add_library(hullopt::${name} ALIAS hullopt_${name})
  target_include_directories(hullopt_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(hullopt_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE hullopt_warnings ${ARG_PRIVATE_DEPS})
endfunction()
