# Installation of the decant binary, plugins and the plugin SDK (filled in by the plugin host).
