# The simulator's part of the histvs Python module (lib/python defines the
# module, _histvs): the simulated robot, method files in YAML, renderers,
# scenarios, studies, the native loop and recorded sequences.
target_sources(_histvs PRIVATE
  simulator.cpp
  arrays.cpp
  robot_setup.cpp
  method_files.cpp
  renderers.cpp
  scenarios.cpp
  studies.cpp
  timing.cpp
  recordings.cpp)
target_link_libraries(_histvs PRIVATE histvs_sim)
