# Builds build/lib{{name}}.so, the file scene.toml loads:
#     cmake -S . -B build && cmake --build build
cmake_minimum_required(VERSION 3.13)
project({{name}} LANGUAGES {{cmake_lang}})

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_library({{name}} SHARED {{source}})
target_include_directories({{name}} PRIVATE include)
set_target_properties({{name}} PROPERTIES
  {{cmake_lang}}_STANDARD {{cmake_std}}
  {{cmake_lang}}_STANDARD_REQUIRED ON
  {{cmake_lang}}_EXTENSIONS OFF
  {{cmake_lang}}_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options({{name}} PRIVATE -Wall -Wextra -Werror -pedantic){{cmake_libs}}
