# The robot world side (docs/world.md): physics, wheel controllers,
# scenarios. No SystemC here; the co-simulation builds on these libraries.
add_subdirectory(world)
add_subdirectory(control)
add_subdirectory(scenario)
add_subdirectory(cosim)
