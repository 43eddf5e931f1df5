# The bundled sample of `lineloc gui` (no arguments) and scripts/run.sh: a rendered sequence of
# the procedural room, generated on first use from this description into the user's cache
# ($XDG_CACHE_HOME or ~/.cache, lineloc/sample-<hash of this file>) and reused afterwards.
# Keys: `lineloc synth --help` (the same options). The map the GUI opens is the scene's true edges.
synth:
  scene: room
  frames: 100
  seed: 1
  supersample: 1
  scan_step_deg: 0
