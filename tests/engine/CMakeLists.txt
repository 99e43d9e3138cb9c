add_executable(engine_tests
  test_params.cpp test_laws.cpp test_patch.cpp test_elastic.cpp test_wave.cpp
  test_strength.cpp test_plasticity.cpp test_conservation.cpp test_fluid.cpp test_collapse.cpp
  test_materials.cpp test_force_mode.cpp test_mandel_closed_form.cpp test_post_failure.cpp
  test_shear.cpp test_levers.cpp test_protocol_table.cpp test_param_ranges.cpp test_validity.cpp)
target_include_directories(engine_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(engine_tests PRIVATE hca_engine hca_laws_common GTest::gtest_main)
target_compile_definitions(engine_tests PRIVATE HCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Labels (docs/reliability.md): `unit` = the laws, the parameter registry and bad input, each test
# well under a second; everything else runs the engine on a sample (`physics`; `slow` when one test
# takes more than about 30 s in Release on the loaded 2-core machine). One label per discovered
# test: CMake 3.25's gtest_discover_tests cannot pass a list-valued property (LABELS "a;b" arrives
# as LABELS a b), so these entries carry their kind, not the area.
set(HCA_ENGINE_UNIT_SUITES
    "BadInput.*:DocumentedRange.*:Identity.*:Validity.*:Vocabulary.*:CoulombContact.*:CSolid.*:DruckerPrager.*:Material.*:Nikolaevskiy.*:PairElastic.*:PlaneClosure.*:StressInvariants.*:PoreFluidLaw.*")
gtest_discover_tests(engine_tests TEST_FILTER "${HCA_ENGINE_UNIT_SUITES}"
                     DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
gtest_discover_tests(engine_tests TEST_FILTER "-${HCA_ENGINE_UNIT_SUITES}"
                     DISCOVERY_TIMEOUT 60 PROPERTIES LABELS physics)

# The CLI's bad-input paths end the process with a message and exit code 2.
add_test(NAME cli_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:hca>
         ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli_bad_input PROPERTIES LABELS "engine;unit")

# docs/parameters.md is generated from the registry: it must be current.
add_test(NAME parameters_doc_current
         COMMAND sh -c "$<TARGET_FILE:hca> params --markdown | diff -u ${PROJECT_SOURCE_DIR}/docs/parameters.md -")
set_tests_properties(parameters_doc_current PROPERTIES LABELS "engine;unit")

# The layering rules of ARCHITECTURE.md on the sources (engine/ and fit/ include nothing above them,
# a law takes plain numbers; app/'s raw SQL check is written but off until the report query API).
find_program(HCA_LAYERING_PYTHON NAMES python3)
if(HCA_LAYERING_PYTHON)
  add_test(NAME layering_includes
           COMMAND ${HCA_LAYERING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
  # the checker itself: each planted violation on a scratch copy is found
  add_test(NAME layering_includes_bites
           COMMAND ${HCA_LAYERING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_layering_bites.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(layering_includes layering_includes_bites PROPERTIES LABELS "engine;unit"
                       ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# A run beyond a measured limit says so in its printed line (engine/validity.hpp): the dry Fig. 1
# sample at 500 1/s (inertia number 0.818), W/d = 10.
add_test(NAME cli_outside_validity
         COMMAND sh -c "$<TARGET_FILE:hca> run ${PROJECT_SOURCE_DIR}/scenes/uniaxial-dry.toml --set sample.element_size=0.001 --set loading.strain_rate=500 --out \"$(mktemp -d)\" | grep -F 'MPa (outside validity: inertia number 0.818 > 0.045)'")
set_tests_properties(cli_outside_validity PROPERTIES LABELS "engine;physics")
# A shear run that stops on a stress drop without band fracture is no strength (issue 25): at
# h = 0.1 GPa and k = 0 the 48-row-spacing sample (3-row layer, the coarsest that shows it: at 24
# and 32 spacings with a 2-row layer the band forms) breaks its layer's in-row pairs near 10 %
# shear strain and the stress drops with no layer row gap broken. At 100 1/s (7 s; outside the
# quasi-static limit, which the printed line says) as at 50 1/s (14 s): the same stop, 245.55
# against 245.42 MPa.
add_test(NAME shear_drop_without_band
         COMMAND sh -c "$<TARGET_FILE:hca> run ${PROJECT_SOURCE_DIR}/scenes/shear-undrained.toml --set sample.element_size=0.00024 --set loading.strain_rate=100 --set interface.hardening_modulus=1e8 --set interface.yield_stress=21.7e6 --set run.max_strain=0.3 --out \"$(mktemp -d)\" | grep -E '^status drop_without_band \\(shear stress fell below 0.7 of its peak without band fracture: at most 0% '")
set_tests_properties(shear_drop_without_band PROPERTIES LABELS "engine;physics" TIMEOUT 120)
