# Tests of the ParaView plugin VFRay (label paraview), each on an X server of its own
# (vfray_add_x_test; the MPI ranks of one test, pvserver and its client share theirs):
# pvbatch scenes against the mapper's baselines, composite datasets, a state file round
# trip, loading through PV_PLUGIN_PATH and from an installed tree, 4 MPI ranks against 1, client-server
# with pvserver, and the paraview GUI (an XML test: Tools > Manage Plugins, the
# representation toolbar, the Properties panel, an image comparison).
find_program(VFRAY_PVBATCH pvbatch)
find_program(VFRAY_PVPYTHON pvpython)
find_program(VFRAY_PVSERVER pvserver)
find_program(VFRAY_PARAVIEW paraview)
find_program(VFRAY_MPIEXEC mpiexec)

set(_pv_dir "${CMAKE_CURRENT_SOURCE_DIR}")
set(_pv_out "${CMAKE_CURRENT_BINARY_DIR}")
set(_pv_plugin "${VFRAY_PARAVIEW_PLUGIN_DIR}/VFRay.so")
# The plugin, the tests' helpers and the mapper's Python package (for its counters).
set(_pv_env "VFRAY_PLUGIN=${_pv_plugin}" "VFRAY_PARAVIEW_TESTS=${_pv_dir}"
  "PYTHONPATH=${VFRAY_PYTHONPATH}")

# paraview.NAME (label paraview) on an X server of its own, beside the other tests.
function(vfray_paraview_test name)
  cmake_parse_arguments(_t "" "" "COMMAND;ENV;PROPERTIES" ${ARGN})
  vfray_add_x_test(paraview.${name} COMMAND ${_t_COMMAND})
  set(environment ${_pv_env} ${_t_ENV})
  set_tests_properties(paraview.${name} PROPERTIES LABELS paraview ENVIRONMENT "${environment}"
    ${_t_PROPERTIES})
endfunction()

if(VFRAY_PVBATCH)
  vfray_paraview_test(pvbatch_scenes
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_pvbatch_scenes.py ${_pv_out} ${VFRAY_BLUNTFIN_DIR})
  vfray_paraview_test(composite
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_composite.py ${_pv_out} ${VFRAY_BLUNTFIN_DIR})
  vfray_paraview_test(vectors
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_vectors.py ${_pv_out})
  vfray_paraview_test(no_array
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_no_array.py ${_pv_out})
  vfray_paraview_test(settings
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_settings.py ${_pv_out})
  # The crushed shell, a tangled mesh, against the reference renderer's images that its
  # fixture (Testing/Mapper) wrote beside its .vtu.
  get_property(_pv_crushed_shell GLOBAL PROPERTY VFRAY_CRUSHED_SHELL_DIR)
  vfray_paraview_test(crushed_shell
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_crushed_shell.py ${_pv_out} ${_pv_crushed_shell}
    PROPERTIES FIXTURES_REQUIRED vfray_crushed_shell)
  vfray_paraview_test(state_file.save
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_state_file.py save ${_pv_out}
    PROPERTIES FIXTURES_SETUP vfray_state)
  vfray_paraview_test(state_file.load
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_state_file.py load ${_pv_out}
    PROPERTIES FIXTURES_REQUIRED vfray_state)
endif()

if(VFRAY_PVPYTHON)
  vfray_add_x_test(paraview.plugin_path
    COMMAND ${CMAKE_COMMAND} -E env "PV_PLUGIN_PATH=${VFRAY_PARAVIEW_PLUGIN_DIR}"
      ${VFRAY_PVPYTHON} ${_pv_dir}/check_autoload.py ${_pv_out})
  set_tests_properties(paraview.plugin_path PROPERTIES LABELS paraview ENVIRONMENT "${_pv_env}")
  # cmake --install into a folder of the build tree; the installed plugin must load from
  # there alone (its run path finds the installed libvtkVFRay).
  set(_pv_prefix "${_pv_out}/install")
  add_test(NAME paraview.install
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_pv_prefix})
  set_tests_properties(paraview.install PROPERTIES LABELS paraview FIXTURES_SETUP vfray_install)
  vfray_add_x_test(paraview.installed_plugin
    COMMAND ${CMAKE_COMMAND} -E env
      "PV_PLUGIN_PATH=${_pv_prefix}/${CMAKE_INSTALL_LIBDIR}/${VFRAY_PARAVIEW_PLUGIN_SUBDIR}/VFRay"
      ${VFRAY_PVPYTHON} ${_pv_dir}/check_autoload.py ${_pv_out}/install)
  set_tests_properties(paraview.installed_plugin PROPERTIES LABELS paraview
    FIXTURES_REQUIRED vfray_install ENVIRONMENT "VFRAY_PARAVIEW_TESTS=${_pv_dir}"
    PASS_REGULAR_EXPRESSION "loaded from PV_PLUGIN_PATH=${_pv_prefix}")
endif()

if(VFRAY_PVBATCH AND VFRAY_MPIEXEC)
  # Blunt Fin at 512x512 on 1 and 4 ranks; skipped (125) without the data.
  vfray_paraview_test(distributed
    COMMAND ${VFRAY_PYTHON} ${_pv_dir}/test_distributed.py ${_pv_out} ${VFRAY_BLUNTFIN_DIR} 512 5
    PROPERTIES SKIP_RETURN_CODE 125 TIMEOUT 900)
  # 4 and 8 ranks against 1, one frame each: Blunt Fin (skipped without the data), the
  # coarse C shell, whose big cells the regions' planes cut, and the Wavelet.
  vfray_paraview_test(distributed_equal.bluntfin
    COMMAND ${VFRAY_PYTHON} ${_pv_dir}/test_distributed_equal.py ${_pv_out} ${VFRAY_BLUNTFIN_DIR} 4 8
    PROPERTIES SKIP_RETURN_CODE 125 TIMEOUT 1500)
  vfray_paraview_test(distributed_equal.cshell
    COMMAND ${VFRAY_PYTHON} ${_pv_dir}/test_distributed_equal.py ${_pv_out} cshell:4 4 8
    PROPERTIES TIMEOUT 900)
  # The Wavelet, made piece by piece on the ranks, whose regions' planes run along its
  # cells' faces and edges: the cut leaves flat pieces that rounding folds.
  vfray_paraview_test(distributed_equal.wavelet
    COMMAND ${VFRAY_PYTHON} ${_pv_dir}/test_distributed_equal.py ${_pv_out} wavelet 4 8
    PROPERTIES TIMEOUT 900)
  # The crushed shell (its fixture's .vtu, read on rank 0), a tangled mesh, on 4 ranks,
  # coloured by its stress, which differs from layer to layer where they overlap: each
  # point takes the largest of the cells holding it, whatever rank holds them.
  vfray_paraview_test(distributed_equal.crushed_shell
    COMMAND ${VFRAY_PYTHON} ${_pv_dir}/test_distributed_equal.py ${_pv_out} crushed:${_pv_crushed_shell} 4
    PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED vfray_crushed_shell)
endif()

if(VFRAY_PVSERVER AND VFRAY_PVPYTHON)
  vfray_paraview_test(client_server
    COMMAND ${VFRAY_PYTHON} ${_pv_dir}/test_client_server.py ${_pv_out}
    PROPERTIES TIMEOUT 300)
endif()

if(VFRAY_PARAVIEW)
  set(VFRAY_PLUGIN_FILE "${_pv_plugin}")
  set(VFRAY_BASELINE_DIR "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline")
  set(VFRAY_GUI_SETUP "${_pv_dir}/gui_setup.py")
  configure_file(gui_select_vfray.xml.in ${_pv_out}/gui_select_vfray.xml @ONLY)
  # The XML player reports a failed image comparison in its output, not in the exit code.
  vfray_paraview_test(gui
    COMMAND ${VFRAY_PARAVIEW} --dr --test-script=${_pv_out}/gui_select_vfray.xml
      --test-directory=${_pv_out} --exit
    PROPERTIES TIMEOUT 120
      PASS_REGULAR_EXPRESSION "Success =  true"
      FAIL_REGULAR_EXPRESSION "critical:|FAILED")
  # The same from Solid Color: the plugin's GUI part picks the array (where it is built).
  get_property(_pv_gui GLOBAL PROPERTY VFRAY_PLUGIN_GUI)
  if(_pv_gui)
    vfray_paraview_test(gui_pick_array
      COMMAND ${VFRAY_PARAVIEW} --dr --test-script=${_pv_out}/gui_select_vfray.xml
        --test-directory=${_pv_out}/pick --exit
      ENV VFRAY_GUI_SOLID_COLOR=1
      PROPERTIES TIMEOUT 120
        PASS_REGULAR_EXPRESSION "Success =  true"
        FAIL_REGULAR_EXPRESSION "critical:|FAILED")
  endif()
endif()

if(VFRAY_PVBATCH)
  # The Python example of plugin/README.md, as written there.
  vfray_paraview_test(readme
    COMMAND ${VFRAY_PVBATCH} ${_pv_dir}/test_readme.py ${PROJECT_SOURCE_DIR}/plugin/README.md ${_pv_out})
endif()
