"""Checking a mission file: syntax (`missionc.syntax`) then meaning, into the Mission IR.

`mission_file.load_mission(path) -> Mission` reads, parses, validates and resolves a file;
`resolve` holds every MC2xx check; `powerline` generates targets and obstacles from a
`powerline` section.
"""
