# expect: :3: video.fps: must be > 0.0 and <= 1000.0
video:
  fps: 5000
