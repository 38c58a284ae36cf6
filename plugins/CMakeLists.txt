# plugins: see the module's README
