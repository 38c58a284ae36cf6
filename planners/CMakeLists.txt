# planners: see the module's README
