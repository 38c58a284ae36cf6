# Skill plugins, one folder each.
