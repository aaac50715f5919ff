# expect: :2: description: not valid UTF-8
description: café (Latin-1)
