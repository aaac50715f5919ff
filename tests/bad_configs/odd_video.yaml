# expect: :3: video.width: must be even
video:
  width: 641
