# render: see the module's README
