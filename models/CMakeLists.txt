# models: see the module's README
