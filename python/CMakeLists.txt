# The Python module omnibench (docs/python.md): the C++ core omnibench._core (pybind11) and the
# package's Python files, laid out in <build>/python/omnibench so that the build tree imports with
# PYTHONPATH=<build>/python.
set(OMNI_PYTHON_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
set(OMNI_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/omnibench)

pybind11_add_module(omnibench_core MODULE NO_EXTRAS src/module.cpp)
set_target_properties(omnibench_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${OMNI_PYTHON_PACKAGE_DIR})
target_link_libraries(omnibench_core PRIVATE omni::rig omni::config omni::bench omni::sim_link omni::plant
                                             omni::warnings)
# SimRobot.render: the viewer's floor drawing, rendered on the CPU (where Dear ImGui is found).
if(TARGET omni_view_floor)
  target_link_libraries(omnibench_core PRIVATE omni::view_floor)
  target_compile_definitions(omnibench_core PRIVATE OMNI_PYTHON_HAVE_VIEW)
endif()

# The package's Python files beside the module, copied whenever they change.
file(GLOB OMNI_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/omnibench/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/omnibench/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/omnibench/py.typed)
set(OMNI_PYTHON_COPIES "")
foreach(source IN LISTS OMNI_PYTHON_SOURCES)
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${OMNI_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${OMNI_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${source} VERBATIM)
  list(APPEND OMNI_PYTHON_COPIES ${OMNI_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(omnibench_python ALL DEPENDS ${OMNI_PYTHON_COPIES} omnibench_core)

# The wheel (pyproject.toml: `pip install .`): the package at the wheel's root, the shipped robots
# and scenarios in omnibench/data, which the package's __init__ points the loaders at.
option(OMNI_PYTHON_WHEEL "Install the Python package as a wheel's content (set by pyproject.toml)" OFF)
if(OMNI_PYTHON_WHEEL)
  install(TARGETS omnibench_core LIBRARY DESTINATION omnibench COMPONENT python)
  install(FILES ${OMNI_PYTHON_SOURCES} DESTINATION omnibench COMPONENT python)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots ${PROJECT_SOURCE_DIR}/scenarios DESTINATION omnibench/data
          COMPONENT python)
endif()
