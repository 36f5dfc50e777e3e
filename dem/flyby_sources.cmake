# Flyby pieces of the DEM library: the stellar tide, the fragment finder
# and the flyby stage. Included by dem/CMakeLists.txt, paths relative to dem/.
set(TIDALFRAG_FLYBY_SOURCES tidal_field.cpp fragments.cpp flyby_config.cpp flyby_stage.cpp initial_spin.cpp flyby_convergence.cpp flyby_record.cpp flyby_checkpoint.cpp flyby_snapshots.cpp)
