name: bad
seed: 1
description: "café au lait"
