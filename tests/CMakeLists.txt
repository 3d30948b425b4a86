add_subdirectory(plugins)
add_subdirectory(framework)
add_subdirectory(e2e)
add_subdirectory(pipelines)
