# 1,001 obstacles: 10,000 were accepted, and law (15) simulated 5 s in 73 s.
name: paper_method2
description: 'Method 2: the mixed task function e'' = (1 - mu) e_VS + mu e_AV and law (15). The base passes an obstacle on its right while the arm compensates, so that the camera keeps on performing the
  positioning task on its "virtual rail" towards the target.

  '
scene:
  target:
    center: [9.0, 7.04]
    facing_deg: 180.0
    side: 0.5
    desired_distance: 1.0
  obstacles:
  - type: circle
    center: [20.0, 20.0]
    radius: 0.1
  - type: circle
    center: [20.5, 20.0]
    radius: 0.1
  - type: circle
    center: [21.0, 20.0]
    radius: 0.1
  - type: circle
    center: [21.5, 20.0]
    radius: 0.1
  - type: circle
    center: [22.0, 20.0]
    radius: 0.1
  - type: circle
    center: [22.5, 20.0]
    radius: 0.1
  - type: circle
    center: [23.0, 20.0]
    radius: 0.1
  - type: circle
    center: [23.5, 20.0]
    radius: 0.1
  - type: circle
    center: [24.0, 20.0]
    radius: 0.1
  - type: circle
    center: [24.5, 20.0]
    radius: 0.1
  - type: circle
    center: [25.0, 20.0]
    radius: 0.1
  - type: circle
    center: [25.5, 20.0]
    radius: 0.1
  - type: circle
    center: [26.0, 20.0]
    radius: 0.1
  - type: circle
    center: [26.5, 20.0]
    radius: 0.1
  - type: circle
    center: [27.0, 20.0]
    radius: 0.1
  - type: circle
    center: [27.5, 20.0]
    radius: 0.1
  - type: circle
    center: [28.0, 20.0]
    radius: 0.1
  - type: circle
    center: [28.5, 20.0]
    radius: 0.1
  - type: circle
    center: [29.0, 20.0]
    radius: 0.1
  - type: circle
    center: [29.5, 20.0]
    radius: 0.1
  - type: circle
    center: [30.0, 20.0]
    radius: 0.1
  - type: circle
    center: [30.5, 20.0]
    radius: 0.1
  - type: circle
    center: [31.0, 20.0]
    radius: 0.1
  - type: circle
    center: [31.5, 20.0]
    radius: 0.1
  - type: circle
    center: [32.0, 20.0]
    radius: 0.1
  - type: circle
    center: [32.5, 20.0]
    radius: 0.1
  - type: circle
    center: [33.0, 20.0]
    radius: 0.1
  - type: circle
    center: [33.5, 20.0]
    radius: 0.1
  - type: circle
    center: [34.0, 20.0]
    radius: 0.1
  - type: circle
    center: [34.5, 20.0]
    radius: 0.1
  - type: circle
    center: [35.0, 20.0]
    radius: 0.1
  - type: circle
    center: [35.5, 20.0]
    radius: 0.1
  - type: circle
    center: [36.0, 20.0]
    radius: 0.1
  - type: circle
    center: [36.5, 20.0]
    radius: 0.1
  - type: circle
    center: [37.0, 20.0]
    radius: 0.1
  - type: circle
    center: [37.5, 20.0]
    radius: 0.1
  - type: circle
    center: [38.0, 20.0]
    radius: 0.1
  - type: circle
    center: [38.5, 20.0]
    radius: 0.1
  - type: circle
    center: [39.0, 20.0]
    radius: 0.1
  - type: circle
    center: [39.5, 20.0]
    radius: 0.1
  - type: circle
    center: [40.0, 20.0]
    radius: 0.1
  - type: circle
    center: [40.5, 20.0]
    radius: 0.1
  - type: circle
    center: [41.0, 20.0]
    radius: 0.1
  - type: circle
    center: [41.5, 20.0]
    radius: 0.1
  - type: circle
    center: [42.0, 20.0]
    radius: 0.1
  - type: circle
    center: [42.5, 20.0]
    radius: 0.1
  - type: circle
    center: [43.0, 20.0]
    radius: 0.1
  - type: circle
    center: [43.5, 20.0]
    radius: 0.1
  - type: circle
    center: [44.0, 20.0]
    radius: 0.1
  - type: circle
    center: [44.5, 20.0]
    radius: 0.1
  - type: circle
    center: [45.0, 20.0]
    radius: 0.1
  - type: circle
    center: [45.5, 20.0]
    radius: 0.1
  - type: circle
    center: [46.0, 20.0]
    radius: 0.1
  - type: circle
    center: [46.5, 20.0]
    radius: 0.1
  - type: circle
    center: [47.0, 20.0]
    radius: 0.1
  - type: circle
    center: [47.5, 20.0]
    radius: 0.1
  - type: circle
    center: [48.0, 20.0]
    radius: 0.1
  - type: circle
    center: [48.5, 20.0]
    radius: 0.1
  - type: circle
    center: [49.0, 20.0]
    radius: 0.1
  - type: circle
    center: [49.5, 20.0]
    radius: 0.1
  - type: circle
    center: [50.0, 20.0]
    radius: 0.1
  - type: circle
    center: [50.5, 20.0]
    radius: 0.1
  - type: circle
    center: [51.0, 20.0]
    radius: 0.1
  - type: circle
    center: [51.5, 20.0]
    radius: 0.1
  - type: circle
    center: [52.0, 20.0]
    radius: 0.1
  - type: circle
    center: [52.5, 20.0]
    radius: 0.1
  - type: circle
    center: [53.0, 20.0]
    radius: 0.1
  - type: circle
    center: [53.5, 20.0]
    radius: 0.1
  - type: circle
    center: [54.0, 20.0]
    radius: 0.1
  - type: circle
    center: [54.5, 20.0]
    radius: 0.1
  - type: circle
    center: [55.0, 20.0]
    radius: 0.1
  - type: circle
    center: [55.5, 20.0]
    radius: 0.1
  - type: circle
    center: [56.0, 20.0]
    radius: 0.1
  - type: circle
    center: [56.5, 20.0]
    radius: 0.1
  - type: circle
    center: [57.0, 20.0]
    radius: 0.1
  - type: circle
    center: [57.5, 20.0]
    radius: 0.1
  - type: circle
    center: [58.0, 20.0]
    radius: 0.1
  - type: circle
    center: [58.5, 20.0]
    radius: 0.1
  - type: circle
    center: [59.0, 20.0]
    radius: 0.1
  - type: circle
    center: [59.5, 20.0]
    radius: 0.1
  - type: circle
    center: [60.0, 20.0]
    radius: 0.1
  - type: circle
    center: [60.5, 20.0]
    radius: 0.1
  - type: circle
    center: [61.0, 20.0]
    radius: 0.1
  - type: circle
    center: [61.5, 20.0]
    radius: 0.1
  - type: circle
    center: [62.0, 20.0]
    radius: 0.1
  - type: circle
    center: [62.5, 20.0]
    radius: 0.1
  - type: circle
    center: [63.0, 20.0]
    radius: 0.1
  - type: circle
    center: [63.5, 20.0]
    radius: 0.1
  - type: circle
    center: [64.0, 20.0]
    radius: 0.1
  - type: circle
    center: [64.5, 20.0]
    radius: 0.1
  - type: circle
    center: [65.0, 20.0]
    radius: 0.1
  - type: circle
    center: [65.5, 20.0]
    radius: 0.1
  - type: circle
    center: [66.0, 20.0]
    radius: 0.1
  - type: circle
    center: [66.5, 20.0]
    radius: 0.1
  - type: circle
    center: [67.0, 20.0]
    radius: 0.1
  - type: circle
    center: [67.5, 20.0]
    radius: 0.1
  - type: circle
    center: [68.0, 20.0]
    radius: 0.1
  - type: circle
    center: [68.5, 20.0]
    radius: 0.1
  - type: circle
    center: [69.0, 20.0]
    radius: 0.1
  - type: circle
    center: [69.5, 20.0]
    radius: 0.1
  - type: circle
    center: [20.0, 20.5]
    radius: 0.1
  - type: circle
    center: [20.5, 20.5]
    radius: 0.1
  - type: circle
    center: [21.0, 20.5]
    radius: 0.1
  - type: circle
    center: [21.5, 20.5]
    radius: 0.1
  - type: circle
    center: [22.0, 20.5]
    radius: 0.1
  - type: circle
    center: [22.5, 20.5]
    radius: 0.1
  - type: circle
    center: [23.0, 20.5]
    radius: 0.1
  - type: circle
    center: [23.5, 20.5]
    radius: 0.1
  - type: circle
    center: [24.0, 20.5]
    radius: 0.1
  - type: circle
    center: [24.5, 20.5]
    radius: 0.1
  - type: circle
    center: [25.0, 20.5]
    radius: 0.1
  - type: circle
    center: [25.5, 20.5]
    radius: 0.1
  - type: circle
    center: [26.0, 20.5]
    radius: 0.1
  - type: circle
    center: [26.5, 20.5]
    radius: 0.1
  - type: circle
    center: [27.0, 20.5]
    radius: 0.1
  - type: circle
    center: [27.5, 20.5]
    radius: 0.1
  - type: circle
    center: [28.0, 20.5]
    radius: 0.1
  - type: circle
    center: [28.5, 20.5]
    radius: 0.1
  - type: circle
    center: [29.0, 20.5]
    radius: 0.1
  - type: circle
    center: [29.5, 20.5]
    radius: 0.1
  - type: circle
    center: [30.0, 20.5]
    radius: 0.1
  - type: circle
    center: [30.5, 20.5]
    radius: 0.1
  - type: circle
    center: [31.0, 20.5]
    radius: 0.1
  - type: circle
    center: [31.5, 20.5]
    radius: 0.1
  - type: circle
    center: [32.0, 20.5]
    radius: 0.1
  - type: circle
    center: [32.5, 20.5]
    radius: 0.1
  - type: circle
    center: [33.0, 20.5]
    radius: 0.1
  - type: circle
    center: [33.5, 20.5]
    radius: 0.1
  - type: circle
    center: [34.0, 20.5]
    radius: 0.1
  - type: circle
    center: [34.5, 20.5]
    radius: 0.1
  - type: circle
    center: [35.0, 20.5]
    radius: 0.1
  - type: circle
    center: [35.5, 20.5]
    radius: 0.1
  - type: circle
    center: [36.0, 20.5]
    radius: 0.1
  - type: circle
    center: [36.5, 20.5]
    radius: 0.1
  - type: circle
    center: [37.0, 20.5]
    radius: 0.1
  - type: circle
    center: [37.5, 20.5]
    radius: 0.1
  - type: circle
    center: [38.0, 20.5]
    radius: 0.1
  - type: circle
    center: [38.5, 20.5]
    radius: 0.1
  - type: circle
    center: [39.0, 20.5]
    radius: 0.1
  - type: circle
    center: [39.5, 20.5]
    radius: 0.1
  - type: circle
    center: [40.0, 20.5]
    radius: 0.1
  - type: circle
    center: [40.5, 20.5]
    radius: 0.1
  - type: circle
    center: [41.0, 20.5]
    radius: 0.1
  - type: circle
    center: [41.5, 20.5]
    radius: 0.1
  - type: circle
    center: [42.0, 20.5]
    radius: 0.1
  - type: circle
    center: [42.5, 20.5]
    radius: 0.1
  - type: circle
    center: [43.0, 20.5]
    radius: 0.1
  - type: circle
    center: [43.5, 20.5]
    radius: 0.1
  - type: circle
    center: [44.0, 20.5]
    radius: 0.1
  - type: circle
    center: [44.5, 20.5]
    radius: 0.1
  - type: circle
    center: [45.0, 20.5]
    radius: 0.1
  - type: circle
    center: [45.5, 20.5]
    radius: 0.1
  - type: circle
    center: [46.0, 20.5]
    radius: 0.1
  - type: circle
    center: [46.5, 20.5]
    radius: 0.1
  - type: circle
    center: [47.0, 20.5]
    radius: 0.1
  - type: circle
    center: [47.5, 20.5]
    radius: 0.1
  - type: circle
    center: [48.0, 20.5]
    radius: 0.1
  - type: circle
    center: [48.5, 20.5]
    radius: 0.1
  - type: circle
    center: [49.0, 20.5]
    radius: 0.1
  - type: circle
    center: [49.5, 20.5]
    radius: 0.1
  - type: circle
    center: [50.0, 20.5]
    radius: 0.1
  - type: circle
    center: [50.5, 20.5]
    radius: 0.1
  - type: circle
    center: [51.0, 20.5]
    radius: 0.1
  - type: circle
    center: [51.5, 20.5]
    radius: 0.1
  - type: circle
    center: [52.0, 20.5]
    radius: 0.1
  - type: circle
    center: [52.5, 20.5]
    radius: 0.1
  - type: circle
    center: [53.0, 20.5]
    radius: 0.1
  - type: circle
    center: [53.5, 20.5]
    radius: 0.1
  - type: circle
    center: [54.0, 20.5]
    radius: 0.1
  - type: circle
    center: [54.5, 20.5]
    radius: 0.1
  - type: circle
    center: [55.0, 20.5]
    radius: 0.1
  - type: circle
    center: [55.5, 20.5]
    radius: 0.1
  - type: circle
    center: [56.0, 20.5]
    radius: 0.1
  - type: circle
    center: [56.5, 20.5]
    radius: 0.1
  - type: circle
    center: [57.0, 20.5]
    radius: 0.1
  - type: circle
    center: [57.5, 20.5]
    radius: 0.1
  - type: circle
    center: [58.0, 20.5]
    radius: 0.1
  - type: circle
    center: [58.5, 20.5]
    radius: 0.1
  - type: circle
    center: [59.0, 20.5]
    radius: 0.1
  - type: circle
    center: [59.5, 20.5]
    radius: 0.1
  - type: circle
    center: [60.0, 20.5]
    radius: 0.1
  - type: circle
    center: [60.5, 20.5]
    radius: 0.1
  - type: circle
    center: [61.0, 20.5]
    radius: 0.1
  - type: circle
    center: [61.5, 20.5]
    radius: 0.1
  - type: circle
    center: [62.0, 20.5]
    radius: 0.1
  - type: circle
    center: [62.5, 20.5]
    radius: 0.1
  - type: circle
    center: [63.0, 20.5]
    radius: 0.1
  - type: circle
    center: [63.5, 20.5]
    radius: 0.1
  - type: circle
    center: [64.0, 20.5]
    radius: 0.1
  - type: circle
    center: [64.5, 20.5]
    radius: 0.1
  - type: circle
    center: [65.0, 20.5]
    radius: 0.1
  - type: circle
    center: [65.5, 20.5]
    radius: 0.1
  - type: circle
    center: [66.0, 20.5]
    radius: 0.1
  - type: circle
    center: [66.5, 20.5]
    radius: 0.1
  - type: circle
    center: [67.0, 20.5]
    radius: 0.1
  - type: circle
    center: [67.5, 20.5]
    radius: 0.1
  - type: circle
    center: [68.0, 20.5]
    radius: 0.1
  - type: circle
    center: [68.5, 20.5]
    radius: 0.1
  - type: circle
    center: [69.0, 20.5]
    radius: 0.1
  - type: circle
    center: [69.5, 20.5]
    radius: 0.1
  - type: circle
    center: [20.0, 21.0]
    radius: 0.1
  - type: circle
    center: [20.5, 21.0]
    radius: 0.1
  - type: circle
    center: [21.0, 21.0]
    radius: 0.1
  - type: circle
    center: [21.5, 21.0]
    radius: 0.1
  - type: circle
    center: [22.0, 21.0]
    radius: 0.1
  - type: circle
    center: [22.5, 21.0]
    radius: 0.1
  - type: circle
    center: [23.0, 21.0]
    radius: 0.1
  - type: circle
    center: [23.5, 21.0]
    radius: 0.1
  - type: circle
    center: [24.0, 21.0]
    radius: 0.1
  - type: circle
    center: [24.5, 21.0]
    radius: 0.1
  - type: circle
    center: [25.0, 21.0]
    radius: 0.1
  - type: circle
    center: [25.5, 21.0]
    radius: 0.1
  - type: circle
    center: [26.0, 21.0]
    radius: 0.1
  - type: circle
    center: [26.5, 21.0]
    radius: 0.1
  - type: circle
    center: [27.0, 21.0]
    radius: 0.1
  - type: circle
    center: [27.5, 21.0]
    radius: 0.1
  - type: circle
    center: [28.0, 21.0]
    radius: 0.1
  - type: circle
    center: [28.5, 21.0]
    radius: 0.1
  - type: circle
    center: [29.0, 21.0]
    radius: 0.1
  - type: circle
    center: [29.5, 21.0]
    radius: 0.1
  - type: circle
    center: [30.0, 21.0]
    radius: 0.1
  - type: circle
    center: [30.5, 21.0]
    radius: 0.1
  - type: circle
    center: [31.0, 21.0]
    radius: 0.1
  - type: circle
    center: [31.5, 21.0]
    radius: 0.1
  - type: circle
    center: [32.0, 21.0]
    radius: 0.1
  - type: circle
    center: [32.5, 21.0]
    radius: 0.1
  - type: circle
    center: [33.0, 21.0]
    radius: 0.1
  - type: circle
    center: [33.5, 21.0]
    radius: 0.1
  - type: circle
    center: [34.0, 21.0]
    radius: 0.1
  - type: circle
    center: [34.5, 21.0]
    radius: 0.1
  - type: circle
    center: [35.0, 21.0]
    radius: 0.1
  - type: circle
    center: [35.5, 21.0]
    radius: 0.1
  - type: circle
    center: [36.0, 21.0]
    radius: 0.1
  - type: circle
    center: [36.5, 21.0]
    radius: 0.1
  - type: circle
    center: [37.0, 21.0]
    radius: 0.1
  - type: circle
    center: [37.5, 21.0]
    radius: 0.1
  - type: circle
    center: [38.0, 21.0]
    radius: 0.1
  - type: circle
    center: [38.5, 21.0]
    radius: 0.1
  - type: circle
    center: [39.0, 21.0]
    radius: 0.1
  - type: circle
    center: [39.5, 21.0]
    radius: 0.1
  - type: circle
    center: [40.0, 21.0]
    radius: 0.1
  - type: circle
    center: [40.5, 21.0]
    radius: 0.1
  - type: circle
    center: [41.0, 21.0]
    radius: 0.1
  - type: circle
    center: [41.5, 21.0]
    radius: 0.1
  - type: circle
    center: [42.0, 21.0]
    radius: 0.1
  - type: circle
    center: [42.5, 21.0]
    radius: 0.1
  - type: circle
    center: [43.0, 21.0]
    radius: 0.1
  - type: circle
    center: [43.5, 21.0]
    radius: 0.1
  - type: circle
    center: [44.0, 21.0]
    radius: 0.1
  - type: circle
    center: [44.5, 21.0]
    radius: 0.1
  - type: circle
    center: [45.0, 21.0]
    radius: 0.1
  - type: circle
    center: [45.5, 21.0]
    radius: 0.1
  - type: circle
    center: [46.0, 21.0]
    radius: 0.1
  - type: circle
    center: [46.5, 21.0]
    radius: 0.1
  - type: circle
    center: [47.0, 21.0]
    radius: 0.1
  - type: circle
    center: [47.5, 21.0]
    radius: 0.1
  - type: circle
    center: [48.0, 21.0]
    radius: 0.1
  - type: circle
    center: [48.5, 21.0]
    radius: 0.1
  - type: circle
    center: [49.0, 21.0]
    radius: 0.1
  - type: circle
    center: [49.5, 21.0]
    radius: 0.1
  - type: circle
    center: [50.0, 21.0]
    radius: 0.1
  - type: circle
    center: [50.5, 21.0]
    radius: 0.1
  - type: circle
    center: [51.0, 21.0]
    radius: 0.1
  - type: circle
    center: [51.5, 21.0]
    radius: 0.1
  - type: circle
    center: [52.0, 21.0]
    radius: 0.1
  - type: circle
    center: [52.5, 21.0]
    radius: 0.1
  - type: circle
    center: [53.0, 21.0]
    radius: 0.1
  - type: circle
    center: [53.5, 21.0]
    radius: 0.1
  - type: circle
    center: [54.0, 21.0]
    radius: 0.1
  - type: circle
    center: [54.5, 21.0]
    radius: 0.1
  - type: circle
    center: [55.0, 21.0]
    radius: 0.1
  - type: circle
    center: [55.5, 21.0]
    radius: 0.1
  - type: circle
    center: [56.0, 21.0]
    radius: 0.1
  - type: circle
    center: [56.5, 21.0]
    radius: 0.1
  - type: circle
    center: [57.0, 21.0]
    radius: 0.1
  - type: circle
    center: [57.5, 21.0]
    radius: 0.1
  - type: circle
    center: [58.0, 21.0]
    radius: 0.1
  - type: circle
    center: [58.5, 21.0]
    radius: 0.1
  - type: circle
    center: [59.0, 21.0]
    radius: 0.1
  - type: circle
    center: [59.5, 21.0]
    radius: 0.1
  - type: circle
    center: [60.0, 21.0]
    radius: 0.1
  - type: circle
    center: [60.5, 21.0]
    radius: 0.1
  - type: circle
    center: [61.0, 21.0]
    radius: 0.1
  - type: circle
    center: [61.5, 21.0]
    radius: 0.1
  - type: circle
    center: [62.0, 21.0]
    radius: 0.1
  - type: circle
    center: [62.5, 21.0]
    radius: 0.1
  - type: circle
    center: [63.0, 21.0]
    radius: 0.1
  - type: circle
    center: [63.5, 21.0]
    radius: 0.1
  - type: circle
    center: [64.0, 21.0]
    radius: 0.1
  - type: circle
    center: [64.5, 21.0]
    radius: 0.1
  - type: circle
    center: [65.0, 21.0]
    radius: 0.1
  - type: circle
    center: [65.5, 21.0]
    radius: 0.1
  - type: circle
    center: [66.0, 21.0]
    radius: 0.1
  - type: circle
    center: [66.5, 21.0]
    radius: 0.1
  - type: circle
    center: [67.0, 21.0]
    radius: 0.1
  - type: circle
    center: [67.5, 21.0]
    radius: 0.1
  - type: circle
    center: [68.0, 21.0]
    radius: 0.1
  - type: circle
    center: [68.5, 21.0]
    radius: 0.1
  - type: circle
    center: [69.0, 21.0]
    radius: 0.1
  - type: circle
    center: [69.5, 21.0]
    radius: 0.1
  - type: circle
    center: [20.0, 21.5]
    radius: 0.1
  - type: circle
    center: [20.5, 21.5]
    radius: 0.1
  - type: circle
    center: [21.0, 21.5]
    radius: 0.1
  - type: circle
    center: [21.5, 21.5]
    radius: 0.1
  - type: circle
    center: [22.0, 21.5]
    radius: 0.1
  - type: circle
    center: [22.5, 21.5]
    radius: 0.1
  - type: circle
    center: [23.0, 21.5]
    radius: 0.1
  - type: circle
    center: [23.5, 21.5]
    radius: 0.1
  - type: circle
    center: [24.0, 21.5]
    radius: 0.1
  - type: circle
    center: [24.5, 21.5]
    radius: 0.1
  - type: circle
    center: [25.0, 21.5]
    radius: 0.1
  - type: circle
    center: [25.5, 21.5]
    radius: 0.1
  - type: circle
    center: [26.0, 21.5]
    radius: 0.1
  - type: circle
    center: [26.5, 21.5]
    radius: 0.1
  - type: circle
    center: [27.0, 21.5]
    radius: 0.1
  - type: circle
    center: [27.5, 21.5]
    radius: 0.1
  - type: circle
    center: [28.0, 21.5]
    radius: 0.1
  - type: circle
    center: [28.5, 21.5]
    radius: 0.1
  - type: circle
    center: [29.0, 21.5]
    radius: 0.1
  - type: circle
    center: [29.5, 21.5]
    radius: 0.1
  - type: circle
    center: [30.0, 21.5]
    radius: 0.1
  - type: circle
    center: [30.5, 21.5]
    radius: 0.1
  - type: circle
    center: [31.0, 21.5]
    radius: 0.1
  - type: circle
    center: [31.5, 21.5]
    radius: 0.1
  - type: circle
    center: [32.0, 21.5]
    radius: 0.1
  - type: circle
    center: [32.5, 21.5]
    radius: 0.1
  - type: circle
    center: [33.0, 21.5]
    radius: 0.1
  - type: circle
    center: [33.5, 21.5]
    radius: 0.1
  - type: circle
    center: [34.0, 21.5]
    radius: 0.1
  - type: circle
    center: [34.5, 21.5]
    radius: 0.1
  - type: circle
    center: [35.0, 21.5]
    radius: 0.1
  - type: circle
    center: [35.5, 21.5]
    radius: 0.1
  - type: circle
    center: [36.0, 21.5]
    radius: 0.1
  - type: circle
    center: [36.5, 21.5]
    radius: 0.1
  - type: circle
    center: [37.0, 21.5]
    radius: 0.1
  - type: circle
    center: [37.5, 21.5]
    radius: 0.1
  - type: circle
    center: [38.0, 21.5]
    radius: 0.1
  - type: circle
    center: [38.5, 21.5]
    radius: 0.1
  - type: circle
    center: [39.0, 21.5]
    radius: 0.1
  - type: circle
    center: [39.5, 21.5]
    radius: 0.1
  - type: circle
    center: [40.0, 21.5]
    radius: 0.1
  - type: circle
    center: [40.5, 21.5]
    radius: 0.1
  - type: circle
    center: [41.0, 21.5]
    radius: 0.1
  - type: circle
    center: [41.5, 21.5]
    radius: 0.1
  - type: circle
    center: [42.0, 21.5]
    radius: 0.1
  - type: circle
    center: [42.5, 21.5]
    radius: 0.1
  - type: circle
    center: [43.0, 21.5]
    radius: 0.1
  - type: circle
    center: [43.5, 21.5]
    radius: 0.1
  - type: circle
    center: [44.0, 21.5]
    radius: 0.1
  - type: circle
    center: [44.5, 21.5]
    radius: 0.1
  - type: circle
    center: [45.0, 21.5]
    radius: 0.1
  - type: circle
    center: [45.5, 21.5]
    radius: 0.1
  - type: circle
    center: [46.0, 21.5]
    radius: 0.1
  - type: circle
    center: [46.5, 21.5]
    radius: 0.1
  - type: circle
    center: [47.0, 21.5]
    radius: 0.1
  - type: circle
    center: [47.5, 21.5]
    radius: 0.1
  - type: circle
    center: [48.0, 21.5]
    radius: 0.1
  - type: circle
    center: [48.5, 21.5]
    radius: 0.1
  - type: circle
    center: [49.0, 21.5]
    radius: 0.1
  - type: circle
    center: [49.5, 21.5]
    radius: 0.1
  - type: circle
    center: [50.0, 21.5]
    radius: 0.1
  - type: circle
    center: [50.5, 21.5]
    radius: 0.1
  - type: circle
    center: [51.0, 21.5]
    radius: 0.1
  - type: circle
    center: [51.5, 21.5]
    radius: 0.1
  - type: circle
    center: [52.0, 21.5]
    radius: 0.1
  - type: circle
    center: [52.5, 21.5]
    radius: 0.1
  - type: circle
    center: [53.0, 21.5]
    radius: 0.1
  - type: circle
    center: [53.5, 21.5]
    radius: 0.1
  - type: circle
    center: [54.0, 21.5]
    radius: 0.1
  - type: circle
    center: [54.5, 21.5]
    radius: 0.1
  - type: circle
    center: [55.0, 21.5]
    radius: 0.1
  - type: circle
    center: [55.5, 21.5]
    radius: 0.1
  - type: circle
    center: [56.0, 21.5]
    radius: 0.1
  - type: circle
    center: [56.5, 21.5]
    radius: 0.1
  - type: circle
    center: [57.0, 21.5]
    radius: 0.1
  - type: circle
    center: [57.5, 21.5]
    radius: 0.1
  - type: circle
    center: [58.0, 21.5]
    radius: 0.1
  - type: circle
    center: [58.5, 21.5]
    radius: 0.1
  - type: circle
    center: [59.0, 21.5]
    radius: 0.1
  - type: circle
    center: [59.5, 21.5]
    radius: 0.1
  - type: circle
    center: [60.0, 21.5]
    radius: 0.1
  - type: circle
    center: [60.5, 21.5]
    radius: 0.1
  - type: circle
    center: [61.0, 21.5]
    radius: 0.1
  - type: circle
    center: [61.5, 21.5]
    radius: 0.1
  - type: circle
    center: [62.0, 21.5]
    radius: 0.1
  - type: circle
    center: [62.5, 21.5]
    radius: 0.1
  - type: circle
    center: [63.0, 21.5]
    radius: 0.1
  - type: circle
    center: [63.5, 21.5]
    radius: 0.1
  - type: circle
    center: [64.0, 21.5]
    radius: 0.1
  - type: circle
    center: [64.5, 21.5]
    radius: 0.1
  - type: circle
    center: [65.0, 21.5]
    radius: 0.1
  - type: circle
    center: [65.5, 21.5]
    radius: 0.1
  - type: circle
    center: [66.0, 21.5]
    radius: 0.1
  - type: circle
    center: [66.5, 21.5]
    radius: 0.1
  - type: circle
    center: [67.0, 21.5]
    radius: 0.1
  - type: circle
    center: [67.5, 21.5]
    radius: 0.1
  - type: circle
    center: [68.0, 21.5]
    radius: 0.1
  - type: circle
    center: [68.5, 21.5]
    radius: 0.1
  - type: circle
    center: [69.0, 21.5]
    radius: 0.1
  - type: circle
    center: [69.5, 21.5]
    radius: 0.1
  - type: circle
    center: [20.0, 22.0]
    radius: 0.1
  - type: circle
    center: [20.5, 22.0]
    radius: 0.1
  - type: circle
    center: [21.0, 22.0]
    radius: 0.1
  - type: circle
    center: [21.5, 22.0]
    radius: 0.1
  - type: circle
    center: [22.0, 22.0]
    radius: 0.1
  - type: circle
    center: [22.5, 22.0]
    radius: 0.1
  - type: circle
    center: [23.0, 22.0]
    radius: 0.1
  - type: circle
    center: [23.5, 22.0]
    radius: 0.1
  - type: circle
    center: [24.0, 22.0]
    radius: 0.1
  - type: circle
    center: [24.5, 22.0]
    radius: 0.1
  - type: circle
    center: [25.0, 22.0]
    radius: 0.1
  - type: circle
    center: [25.5, 22.0]
    radius: 0.1
  - type: circle
    center: [26.0, 22.0]
    radius: 0.1
  - type: circle
    center: [26.5, 22.0]
    radius: 0.1
  - type: circle
    center: [27.0, 22.0]
    radius: 0.1
  - type: circle
    center: [27.5, 22.0]
    radius: 0.1
  - type: circle
    center: [28.0, 22.0]
    radius: 0.1
  - type: circle
    center: [28.5, 22.0]
    radius: 0.1
  - type: circle
    center: [29.0, 22.0]
    radius: 0.1
  - type: circle
    center: [29.5, 22.0]
    radius: 0.1
  - type: circle
    center: [30.0, 22.0]
    radius: 0.1
  - type: circle
    center: [30.5, 22.0]
    radius: 0.1
  - type: circle
    center: [31.0, 22.0]
    radius: 0.1
  - type: circle
    center: [31.5, 22.0]
    radius: 0.1
  - type: circle
    center: [32.0, 22.0]
    radius: 0.1
  - type: circle
    center: [32.5, 22.0]
    radius: 0.1
  - type: circle
    center: [33.0, 22.0]
    radius: 0.1
  - type: circle
    center: [33.5, 22.0]
    radius: 0.1
  - type: circle
    center: [34.0, 22.0]
    radius: 0.1
  - type: circle
    center: [34.5, 22.0]
    radius: 0.1
  - type: circle
    center: [35.0, 22.0]
    radius: 0.1
  - type: circle
    center: [35.5, 22.0]
    radius: 0.1
  - type: circle
    center: [36.0, 22.0]
    radius: 0.1
  - type: circle
    center: [36.5, 22.0]
    radius: 0.1
  - type: circle
    center: [37.0, 22.0]
    radius: 0.1
  - type: circle
    center: [37.5, 22.0]
    radius: 0.1
  - type: circle
    center: [38.0, 22.0]
    radius: 0.1
  - type: circle
    center: [38.5, 22.0]
    radius: 0.1
  - type: circle
    center: [39.0, 22.0]
    radius: 0.1
  - type: circle
    center: [39.5, 22.0]
    radius: 0.1
  - type: circle
    center: [40.0, 22.0]
    radius: 0.1
  - type: circle
    center: [40.5, 22.0]
    radius: 0.1
  - type: circle
    center: [41.0, 22.0]
    radius: 0.1
  - type: circle
    center: [41.5, 22.0]
    radius: 0.1
  - type: circle
    center: [42.0, 22.0]
    radius: 0.1
  - type: circle
    center: [42.5, 22.0]
    radius: 0.1
  - type: circle
    center: [43.0, 22.0]
    radius: 0.1
  - type: circle
    center: [43.5, 22.0]
    radius: 0.1
  - type: circle
    center: [44.0, 22.0]
    radius: 0.1
  - type: circle
    center: [44.5, 22.0]
    radius: 0.1
  - type: circle
    center: [45.0, 22.0]
    radius: 0.1
  - type: circle
    center: [45.5, 22.0]
    radius: 0.1
  - type: circle
    center: [46.0, 22.0]
    radius: 0.1
  - type: circle
    center: [46.5, 22.0]
    radius: 0.1
  - type: circle
    center: [47.0, 22.0]
    radius: 0.1
  - type: circle
    center: [47.5, 22.0]
    radius: 0.1
  - type: circle
    center: [48.0, 22.0]
    radius: 0.1
  - type: circle
    center: [48.5, 22.0]
    radius: 0.1
  - type: circle
    center: [49.0, 22.0]
    radius: 0.1
  - type: circle
    center: [49.5, 22.0]
    radius: 0.1
  - type: circle
    center: [50.0, 22.0]
    radius: 0.1
  - type: circle
    center: [50.5, 22.0]
    radius: 0.1
  - type: circle
    center: [51.0, 22.0]
    radius: 0.1
  - type: circle
    center: [51.5, 22.0]
    radius: 0.1
  - type: circle
    center: [52.0, 22.0]
    radius: 0.1
  - type: circle
    center: [52.5, 22.0]
    radius: 0.1
  - type: circle
    center: [53.0, 22.0]
    radius: 0.1
  - type: circle
    center: [53.5, 22.0]
    radius: 0.1
  - type: circle
    center: [54.0, 22.0]
    radius: 0.1
  - type: circle
    center: [54.5, 22.0]
    radius: 0.1
  - type: circle
    center: [55.0, 22.0]
    radius: 0.1
  - type: circle
    center: [55.5, 22.0]
    radius: 0.1
  - type: circle
    center: [56.0, 22.0]
    radius: 0.1
  - type: circle
    center: [56.5, 22.0]
    radius: 0.1
  - type: circle
    center: [57.0, 22.0]
    radius: 0.1
  - type: circle
    center: [57.5, 22.0]
    radius: 0.1
  - type: circle
    center: [58.0, 22.0]
    radius: 0.1
  - type: circle
    center: [58.5, 22.0]
    radius: 0.1
  - type: circle
    center: [59.0, 22.0]
    radius: 0.1
  - type: circle
    center: [59.5, 22.0]
    radius: 0.1
  - type: circle
    center: [60.0, 22.0]
    radius: 0.1
  - type: circle
    center: [60.5, 22.0]
    radius: 0.1
  - type: circle
    center: [61.0, 22.0]
    radius: 0.1
  - type: circle
    center: [61.5, 22.0]
    radius: 0.1
  - type: circle
    center: [62.0, 22.0]
    radius: 0.1
  - type: circle
    center: [62.5, 22.0]
    radius: 0.1
  - type: circle
    center: [63.0, 22.0]
    radius: 0.1
  - type: circle
    center: [63.5, 22.0]
    radius: 0.1
  - type: circle
    center: [64.0, 22.0]
    radius: 0.1
  - type: circle
    center: [64.5, 22.0]
    radius: 0.1
  - type: circle
    center: [65.0, 22.0]
    radius: 0.1
  - type: circle
    center: [65.5, 22.0]
    radius: 0.1
  - type: circle
    center: [66.0, 22.0]
    radius: 0.1
  - type: circle
    center: [66.5, 22.0]
    radius: 0.1
  - type: circle
    center: [67.0, 22.0]
    radius: 0.1
  - type: circle
    center: [67.5, 22.0]
    radius: 0.1
  - type: circle
    center: [68.0, 22.0]
    radius: 0.1
  - type: circle
    center: [68.5, 22.0]
    radius: 0.1
  - type: circle
    center: [69.0, 22.0]
    radius: 0.1
  - type: circle
    center: [69.5, 22.0]
    radius: 0.1
  - type: circle
    center: [20.0, 22.5]
    radius: 0.1
  - type: circle
    center: [20.5, 22.5]
    radius: 0.1
  - type: circle
    center: [21.0, 22.5]
    radius: 0.1
  - type: circle
    center: [21.5, 22.5]
    radius: 0.1
  - type: circle
    center: [22.0, 22.5]
    radius: 0.1
  - type: circle
    center: [22.5, 22.5]
    radius: 0.1
  - type: circle
    center: [23.0, 22.5]
    radius: 0.1
  - type: circle
    center: [23.5, 22.5]
    radius: 0.1
  - type: circle
    center: [24.0, 22.5]
    radius: 0.1
  - type: circle
    center: [24.5, 22.5]
    radius: 0.1
  - type: circle
    center: [25.0, 22.5]
    radius: 0.1
  - type: circle
    center: [25.5, 22.5]
    radius: 0.1
  - type: circle
    center: [26.0, 22.5]
    radius: 0.1
  - type: circle
    center: [26.5, 22.5]
    radius: 0.1
  - type: circle
    center: [27.0, 22.5]
    radius: 0.1
  - type: circle
    center: [27.5, 22.5]
    radius: 0.1
  - type: circle
    center: [28.0, 22.5]
    radius: 0.1
  - type: circle
    center: [28.5, 22.5]
    radius: 0.1
  - type: circle
    center: [29.0, 22.5]
    radius: 0.1
  - type: circle
    center: [29.5, 22.5]
    radius: 0.1
  - type: circle
    center: [30.0, 22.5]
    radius: 0.1
  - type: circle
    center: [30.5, 22.5]
    radius: 0.1
  - type: circle
    center: [31.0, 22.5]
    radius: 0.1
  - type: circle
    center: [31.5, 22.5]
    radius: 0.1
  - type: circle
    center: [32.0, 22.5]
    radius: 0.1
  - type: circle
    center: [32.5, 22.5]
    radius: 0.1
  - type: circle
    center: [33.0, 22.5]
    radius: 0.1
  - type: circle
    center: [33.5, 22.5]
    radius: 0.1
  - type: circle
    center: [34.0, 22.5]
    radius: 0.1
  - type: circle
    center: [34.5, 22.5]
    radius: 0.1
  - type: circle
    center: [35.0, 22.5]
    radius: 0.1
  - type: circle
    center: [35.5, 22.5]
    radius: 0.1
  - type: circle
    center: [36.0, 22.5]
    radius: 0.1
  - type: circle
    center: [36.5, 22.5]
    radius: 0.1
  - type: circle
    center: [37.0, 22.5]
    radius: 0.1
  - type: circle
    center: [37.5, 22.5]
    radius: 0.1
  - type: circle
    center: [38.0, 22.5]
    radius: 0.1
  - type: circle
    center: [38.5, 22.5]
    radius: 0.1
  - type: circle
    center: [39.0, 22.5]
    radius: 0.1
  - type: circle
    center: [39.5, 22.5]
    radius: 0.1
  - type: circle
    center: [40.0, 22.5]
    radius: 0.1
  - type: circle
    center: [40.5, 22.5]
    radius: 0.1
  - type: circle
    center: [41.0, 22.5]
    radius: 0.1
  - type: circle
    center: [41.5, 22.5]
    radius: 0.1
  - type: circle
    center: [42.0, 22.5]
    radius: 0.1
  - type: circle
    center: [42.5, 22.5]
    radius: 0.1
  - type: circle
    center: [43.0, 22.5]
    radius: 0.1
  - type: circle
    center: [43.5, 22.5]
    radius: 0.1
  - type: circle
    center: [44.0, 22.5]
    radius: 0.1
  - type: circle
    center: [44.5, 22.5]
    radius: 0.1
  - type: circle
    center: [45.0, 22.5]
    radius: 0.1
  - type: circle
    center: [45.5, 22.5]
    radius: 0.1
  - type: circle
    center: [46.0, 22.5]
    radius: 0.1
  - type: circle
    center: [46.5, 22.5]
    radius: 0.1
  - type: circle
    center: [47.0, 22.5]
    radius: 0.1
  - type: circle
    center: [47.5, 22.5]
    radius: 0.1
  - type: circle
    center: [48.0, 22.5]
    radius: 0.1
  - type: circle
    center: [48.5, 22.5]
    radius: 0.1
  - type: circle
    center: [49.0, 22.5]
    radius: 0.1
  - type: circle
    center: [49.5, 22.5]
    radius: 0.1
  - type: circle
    center: [50.0, 22.5]
    radius: 0.1
  - type: circle
    center: [50.5, 22.5]
    radius: 0.1
  - type: circle
    center: [51.0, 22.5]
    radius: 0.1
  - type: circle
    center: [51.5, 22.5]
    radius: 0.1
  - type: circle
    center: [52.0, 22.5]
    radius: 0.1
  - type: circle
    center: [52.5, 22.5]
    radius: 0.1
  - type: circle
    center: [53.0, 22.5]
    radius: 0.1
  - type: circle
    center: [53.5, 22.5]
    radius: 0.1
  - type: circle
    center: [54.0, 22.5]
    radius: 0.1
  - type: circle
    center: [54.5, 22.5]
    radius: 0.1
  - type: circle
    center: [55.0, 22.5]
    radius: 0.1
  - type: circle
    center: [55.5, 22.5]
    radius: 0.1
  - type: circle
    center: [56.0, 22.5]
    radius: 0.1
  - type: circle
    center: [56.5, 22.5]
    radius: 0.1
  - type: circle
    center: [57.0, 22.5]
    radius: 0.1
  - type: circle
    center: [57.5, 22.5]
    radius: 0.1
  - type: circle
    center: [58.0, 22.5]
    radius: 0.1
  - type: circle
    center: [58.5, 22.5]
    radius: 0.1
  - type: circle
    center: [59.0, 22.5]
    radius: 0.1
  - type: circle
    center: [59.5, 22.5]
    radius: 0.1
  - type: circle
    center: [60.0, 22.5]
    radius: 0.1
  - type: circle
    center: [60.5, 22.5]
    radius: 0.1
  - type: circle
    center: [61.0, 22.5]
    radius: 0.1
  - type: circle
    center: [61.5, 22.5]
    radius: 0.1
  - type: circle
    center: [62.0, 22.5]
    radius: 0.1
  - type: circle
    center: [62.5, 22.5]
    radius: 0.1
  - type: circle
    center: [63.0, 22.5]
    radius: 0.1
  - type: circle
    center: [63.5, 22.5]
    radius: 0.1
  - type: circle
    center: [64.0, 22.5]
    radius: 0.1
  - type: circle
    center: [64.5, 22.5]
    radius: 0.1
  - type: circle
    center: [65.0, 22.5]
    radius: 0.1
  - type: circle
    center: [65.5, 22.5]
    radius: 0.1
  - type: circle
    center: [66.0, 22.5]
    radius: 0.1
  - type: circle
    center: [66.5, 22.5]
    radius: 0.1
  - type: circle
    center: [67.0, 22.5]
    radius: 0.1
  - type: circle
    center: [67.5, 22.5]
    radius: 0.1
  - type: circle
    center: [68.0, 22.5]
    radius: 0.1
  - type: circle
    center: [68.5, 22.5]
    radius: 0.1
  - type: circle
    center: [69.0, 22.5]
    radius: 0.1
  - type: circle
    center: [69.5, 22.5]
    radius: 0.1
  - type: circle
    center: [20.0, 23.0]
    radius: 0.1
  - type: circle
    center: [20.5, 23.0]
    radius: 0.1
  - type: circle
    center: [21.0, 23.0]
    radius: 0.1
  - type: circle
    center: [21.5, 23.0]
    radius: 0.1
  - type: circle
    center: [22.0, 23.0]
    radius: 0.1
  - type: circle
    center: [22.5, 23.0]
    radius: 0.1
  - type: circle
    center: [23.0, 23.0]
    radius: 0.1
  - type: circle
    center: [23.5, 23.0]
    radius: 0.1
  - type: circle
    center: [24.0, 23.0]
    radius: 0.1
  - type: circle
    center: [24.5, 23.0]
    radius: 0.1
  - type: circle
    center: [25.0, 23.0]
    radius: 0.1
  - type: circle
    center: [25.5, 23.0]
    radius: 0.1
  - type: circle
    center: [26.0, 23.0]
    radius: 0.1
  - type: circle
    center: [26.5, 23.0]
    radius: 0.1
  - type: circle
    center: [27.0, 23.0]
    radius: 0.1
  - type: circle
    center: [27.5, 23.0]
    radius: 0.1
  - type: circle
    center: [28.0, 23.0]
    radius: 0.1
  - type: circle
    center: [28.5, 23.0]
    radius: 0.1
  - type: circle
    center: [29.0, 23.0]
    radius: 0.1
  - type: circle
    center: [29.5, 23.0]
    radius: 0.1
  - type: circle
    center: [30.0, 23.0]
    radius: 0.1
  - type: circle
    center: [30.5, 23.0]
    radius: 0.1
  - type: circle
    center: [31.0, 23.0]
    radius: 0.1
  - type: circle
    center: [31.5, 23.0]
    radius: 0.1
  - type: circle
    center: [32.0, 23.0]
    radius: 0.1
  - type: circle
    center: [32.5, 23.0]
    radius: 0.1
  - type: circle
    center: [33.0, 23.0]
    radius: 0.1
  - type: circle
    center: [33.5, 23.0]
    radius: 0.1
  - type: circle
    center: [34.0, 23.0]
    radius: 0.1
  - type: circle
    center: [34.5, 23.0]
    radius: 0.1
  - type: circle
    center: [35.0, 23.0]
    radius: 0.1
  - type: circle
    center: [35.5, 23.0]
    radius: 0.1
  - type: circle
    center: [36.0, 23.0]
    radius: 0.1
  - type: circle
    center: [36.5, 23.0]
    radius: 0.1
  - type: circle
    center: [37.0, 23.0]
    radius: 0.1
  - type: circle
    center: [37.5, 23.0]
    radius: 0.1
  - type: circle
    center: [38.0, 23.0]
    radius: 0.1
  - type: circle
    center: [38.5, 23.0]
    radius: 0.1
  - type: circle
    center: [39.0, 23.0]
    radius: 0.1
  - type: circle
    center: [39.5, 23.0]
    radius: 0.1
  - type: circle
    center: [40.0, 23.0]
    radius: 0.1
  - type: circle
    center: [40.5, 23.0]
    radius: 0.1
  - type: circle
    center: [41.0, 23.0]
    radius: 0.1
  - type: circle
    center: [41.5, 23.0]
    radius: 0.1
  - type: circle
    center: [42.0, 23.0]
    radius: 0.1
  - type: circle
    center: [42.5, 23.0]
    radius: 0.1
  - type: circle
    center: [43.0, 23.0]
    radius: 0.1
  - type: circle
    center: [43.5, 23.0]
    radius: 0.1
  - type: circle
    center: [44.0, 23.0]
    radius: 0.1
  - type: circle
    center: [44.5, 23.0]
    radius: 0.1
  - type: circle
    center: [45.0, 23.0]
    radius: 0.1
  - type: circle
    center: [45.5, 23.0]
    radius: 0.1
  - type: circle
    center: [46.0, 23.0]
    radius: 0.1
  - type: circle
    center: [46.5, 23.0]
    radius: 0.1
  - type: circle
    center: [47.0, 23.0]
    radius: 0.1
  - type: circle
    center: [47.5, 23.0]
    radius: 0.1
  - type: circle
    center: [48.0, 23.0]
    radius: 0.1
  - type: circle
    center: [48.5, 23.0]
    radius: 0.1
  - type: circle
    center: [49.0, 23.0]
    radius: 0.1
  - type: circle
    center: [49.5, 23.0]
    radius: 0.1
  - type: circle
    center: [50.0, 23.0]
    radius: 0.1
  - type: circle
    center: [50.5, 23.0]
    radius: 0.1
  - type: circle
    center: [51.0, 23.0]
    radius: 0.1
  - type: circle
    center: [51.5, 23.0]
    radius: 0.1
  - type: circle
    center: [52.0, 23.0]
    radius: 0.1
  - type: circle
    center: [52.5, 23.0]
    radius: 0.1
  - type: circle
    center: [53.0, 23.0]
    radius: 0.1
  - type: circle
    center: [53.5, 23.0]
    radius: 0.1
  - type: circle
    center: [54.0, 23.0]
    radius: 0.1
  - type: circle
    center: [54.5, 23.0]
    radius: 0.1
  - type: circle
    center: [55.0, 23.0]
    radius: 0.1
  - type: circle
    center: [55.5, 23.0]
    radius: 0.1
  - type: circle
    center: [56.0, 23.0]
    radius: 0.1
  - type: circle
    center: [56.5, 23.0]
    radius: 0.1
  - type: circle
    center: [57.0, 23.0]
    radius: 0.1
  - type: circle
    center: [57.5, 23.0]
    radius: 0.1
  - type: circle
    center: [58.0, 23.0]
    radius: 0.1
  - type: circle
    center: [58.5, 23.0]
    radius: 0.1
  - type: circle
    center: [59.0, 23.0]
    radius: 0.1
  - type: circle
    center: [59.5, 23.0]
    radius: 0.1
  - type: circle
    center: [60.0, 23.0]
    radius: 0.1
  - type: circle
    center: [60.5, 23.0]
    radius: 0.1
  - type: circle
    center: [61.0, 23.0]
    radius: 0.1
  - type: circle
    center: [61.5, 23.0]
    radius: 0.1
  - type: circle
    center: [62.0, 23.0]
    radius: 0.1
  - type: circle
    center: [62.5, 23.0]
    radius: 0.1
  - type: circle
    center: [63.0, 23.0]
    radius: 0.1
  - type: circle
    center: [63.5, 23.0]
    radius: 0.1
  - type: circle
    center: [64.0, 23.0]
    radius: 0.1
  - type: circle
    center: [64.5, 23.0]
    radius: 0.1
  - type: circle
    center: [65.0, 23.0]
    radius: 0.1
  - type: circle
    center: [65.5, 23.0]
    radius: 0.1
  - type: circle
    center: [66.0, 23.0]
    radius: 0.1
  - type: circle
    center: [66.5, 23.0]
    radius: 0.1
  - type: circle
    center: [67.0, 23.0]
    radius: 0.1
  - type: circle
    center: [67.5, 23.0]
    radius: 0.1
  - type: circle
    center: [68.0, 23.0]
    radius: 0.1
  - type: circle
    center: [68.5, 23.0]
    radius: 0.1
  - type: circle
    center: [69.0, 23.0]
    radius: 0.1
  - type: circle
    center: [69.5, 23.0]
    radius: 0.1
  - type: circle
    center: [20.0, 23.5]
    radius: 0.1
  - type: circle
    center: [20.5, 23.5]
    radius: 0.1
  - type: circle
    center: [21.0, 23.5]
    radius: 0.1
  - type: circle
    center: [21.5, 23.5]
    radius: 0.1
  - type: circle
    center: [22.0, 23.5]
    radius: 0.1
  - type: circle
    center: [22.5, 23.5]
    radius: 0.1
  - type: circle
    center: [23.0, 23.5]
    radius: 0.1
  - type: circle
    center: [23.5, 23.5]
    radius: 0.1
  - type: circle
    center: [24.0, 23.5]
    radius: 0.1
  - type: circle
    center: [24.5, 23.5]
    radius: 0.1
  - type: circle
    center: [25.0, 23.5]
    radius: 0.1
  - type: circle
    center: [25.5, 23.5]
    radius: 0.1
  - type: circle
    center: [26.0, 23.5]
    radius: 0.1
  - type: circle
    center: [26.5, 23.5]
    radius: 0.1
  - type: circle
    center: [27.0, 23.5]
    radius: 0.1
  - type: circle
    center: [27.5, 23.5]
    radius: 0.1
  - type: circle
    center: [28.0, 23.5]
    radius: 0.1
  - type: circle
    center: [28.5, 23.5]
    radius: 0.1
  - type: circle
    center: [29.0, 23.5]
    radius: 0.1
  - type: circle
    center: [29.5, 23.5]
    radius: 0.1
  - type: circle
    center: [30.0, 23.5]
    radius: 0.1
  - type: circle
    center: [30.5, 23.5]
    radius: 0.1
  - type: circle
    center: [31.0, 23.5]
    radius: 0.1
  - type: circle
    center: [31.5, 23.5]
    radius: 0.1
  - type: circle
    center: [32.0, 23.5]
    radius: 0.1
  - type: circle
    center: [32.5, 23.5]
    radius: 0.1
  - type: circle
    center: [33.0, 23.5]
    radius: 0.1
  - type: circle
    center: [33.5, 23.5]
    radius: 0.1
  - type: circle
    center: [34.0, 23.5]
    radius: 0.1
  - type: circle
    center: [34.5, 23.5]
    radius: 0.1
  - type: circle
    center: [35.0, 23.5]
    radius: 0.1
  - type: circle
    center: [35.5, 23.5]
    radius: 0.1
  - type: circle
    center: [36.0, 23.5]
    radius: 0.1
  - type: circle
    center: [36.5, 23.5]
    radius: 0.1
  - type: circle
    center: [37.0, 23.5]
    radius: 0.1
  - type: circle
    center: [37.5, 23.5]
    radius: 0.1
  - type: circle
    center: [38.0, 23.5]
    radius: 0.1
  - type: circle
    center: [38.5, 23.5]
    radius: 0.1
  - type: circle
    center: [39.0, 23.5]
    radius: 0.1
  - type: circle
    center: [39.5, 23.5]
    radius: 0.1
  - type: circle
    center: [40.0, 23.5]
    radius: 0.1
  - type: circle
    center: [40.5, 23.5]
    radius: 0.1
  - type: circle
    center: [41.0, 23.5]
    radius: 0.1
  - type: circle
    center: [41.5, 23.5]
    radius: 0.1
  - type: circle
    center: [42.0, 23.5]
    radius: 0.1
  - type: circle
    center: [42.5, 23.5]
    radius: 0.1
  - type: circle
    center: [43.0, 23.5]
    radius: 0.1
  - type: circle
    center: [43.5, 23.5]
    radius: 0.1
  - type: circle
    center: [44.0, 23.5]
    radius: 0.1
  - type: circle
    center: [44.5, 23.5]
    radius: 0.1
  - type: circle
    center: [45.0, 23.5]
    radius: 0.1
  - type: circle
    center: [45.5, 23.5]
    radius: 0.1
  - type: circle
    center: [46.0, 23.5]
    radius: 0.1
  - type: circle
    center: [46.5, 23.5]
    radius: 0.1
  - type: circle
    center: [47.0, 23.5]
    radius: 0.1
  - type: circle
    center: [47.5, 23.5]
    radius: 0.1
  - type: circle
    center: [48.0, 23.5]
    radius: 0.1
  - type: circle
    center: [48.5, 23.5]
    radius: 0.1
  - type: circle
    center: [49.0, 23.5]
    radius: 0.1
  - type: circle
    center: [49.5, 23.5]
    radius: 0.1
  - type: circle
    center: [50.0, 23.5]
    radius: 0.1
  - type: circle
    center: [50.5, 23.5]
    radius: 0.1
  - type: circle
    center: [51.0, 23.5]
    radius: 0.1
  - type: circle
    center: [51.5, 23.5]
    radius: 0.1
  - type: circle
    center: [52.0, 23.5]
    radius: 0.1
  - type: circle
    center: [52.5, 23.5]
    radius: 0.1
  - type: circle
    center: [53.0, 23.5]
    radius: 0.1
  - type: circle
    center: [53.5, 23.5]
    radius: 0.1
  - type: circle
    center: [54.0, 23.5]
    radius: 0.1
  - type: circle
    center: [54.5, 23.5]
    radius: 0.1
  - type: circle
    center: [55.0, 23.5]
    radius: 0.1
  - type: circle
    center: [55.5, 23.5]
    radius: 0.1
  - type: circle
    center: [56.0, 23.5]
    radius: 0.1
  - type: circle
    center: [56.5, 23.5]
    radius: 0.1
  - type: circle
    center: [57.0, 23.5]
    radius: 0.1
  - type: circle
    center: [57.5, 23.5]
    radius: 0.1
  - type: circle
    center: [58.0, 23.5]
    radius: 0.1
  - type: circle
    center: [58.5, 23.5]
    radius: 0.1
  - type: circle
    center: [59.0, 23.5]
    radius: 0.1
  - type: circle
    center: [59.5, 23.5]
    radius: 0.1
  - type: circle
    center: [60.0, 23.5]
    radius: 0.1
  - type: circle
    center: [60.5, 23.5]
    radius: 0.1
  - type: circle
    center: [61.0, 23.5]
    radius: 0.1
  - type: circle
    center: [61.5, 23.5]
    radius: 0.1
  - type: circle
    center: [62.0, 23.5]
    radius: 0.1
  - type: circle
    center: [62.5, 23.5]
    radius: 0.1
  - type: circle
    center: [63.0, 23.5]
    radius: 0.1
  - type: circle
    center: [63.5, 23.5]
    radius: 0.1
  - type: circle
    center: [64.0, 23.5]
    radius: 0.1
  - type: circle
    center: [64.5, 23.5]
    radius: 0.1
  - type: circle
    center: [65.0, 23.5]
    radius: 0.1
  - type: circle
    center: [65.5, 23.5]
    radius: 0.1
  - type: circle
    center: [66.0, 23.5]
    radius: 0.1
  - type: circle
    center: [66.5, 23.5]
    radius: 0.1
  - type: circle
    center: [67.0, 23.5]
    radius: 0.1
  - type: circle
    center: [67.5, 23.5]
    radius: 0.1
  - type: circle
    center: [68.0, 23.5]
    radius: 0.1
  - type: circle
    center: [68.5, 23.5]
    radius: 0.1
  - type: circle
    center: [69.0, 23.5]
    radius: 0.1
  - type: circle
    center: [69.5, 23.5]
    radius: 0.1
  - type: circle
    center: [20.0, 24.0]
    radius: 0.1
  - type: circle
    center: [20.5, 24.0]
    radius: 0.1
  - type: circle
    center: [21.0, 24.0]
    radius: 0.1
  - type: circle
    center: [21.5, 24.0]
    radius: 0.1
  - type: circle
    center: [22.0, 24.0]
    radius: 0.1
  - type: circle
    center: [22.5, 24.0]
    radius: 0.1
  - type: circle
    center: [23.0, 24.0]
    radius: 0.1
  - type: circle
    center: [23.5, 24.0]
    radius: 0.1
  - type: circle
    center: [24.0, 24.0]
    radius: 0.1
  - type: circle
    center: [24.5, 24.0]
    radius: 0.1
  - type: circle
    center: [25.0, 24.0]
    radius: 0.1
  - type: circle
    center: [25.5, 24.0]
    radius: 0.1
  - type: circle
    center: [26.0, 24.0]
    radius: 0.1
  - type: circle
    center: [26.5, 24.0]
    radius: 0.1
  - type: circle
    center: [27.0, 24.0]
    radius: 0.1
  - type: circle
    center: [27.5, 24.0]
    radius: 0.1
  - type: circle
    center: [28.0, 24.0]
    radius: 0.1
  - type: circle
    center: [28.5, 24.0]
    radius: 0.1
  - type: circle
    center: [29.0, 24.0]
    radius: 0.1
  - type: circle
    center: [29.5, 24.0]
    radius: 0.1
  - type: circle
    center: [30.0, 24.0]
    radius: 0.1
  - type: circle
    center: [30.5, 24.0]
    radius: 0.1
  - type: circle
    center: [31.0, 24.0]
    radius: 0.1
  - type: circle
    center: [31.5, 24.0]
    radius: 0.1
  - type: circle
    center: [32.0, 24.0]
    radius: 0.1
  - type: circle
    center: [32.5, 24.0]
    radius: 0.1
  - type: circle
    center: [33.0, 24.0]
    radius: 0.1
  - type: circle
    center: [33.5, 24.0]
    radius: 0.1
  - type: circle
    center: [34.0, 24.0]
    radius: 0.1
  - type: circle
    center: [34.5, 24.0]
    radius: 0.1
  - type: circle
    center: [35.0, 24.0]
    radius: 0.1
  - type: circle
    center: [35.5, 24.0]
    radius: 0.1
  - type: circle
    center: [36.0, 24.0]
    radius: 0.1
  - type: circle
    center: [36.5, 24.0]
    radius: 0.1
  - type: circle
    center: [37.0, 24.0]
    radius: 0.1
  - type: circle
    center: [37.5, 24.0]
    radius: 0.1
  - type: circle
    center: [38.0, 24.0]
    radius: 0.1
  - type: circle
    center: [38.5, 24.0]
    radius: 0.1
  - type: circle
    center: [39.0, 24.0]
    radius: 0.1
  - type: circle
    center: [39.5, 24.0]
    radius: 0.1
  - type: circle
    center: [40.0, 24.0]
    radius: 0.1
  - type: circle
    center: [40.5, 24.0]
    radius: 0.1
  - type: circle
    center: [41.0, 24.0]
    radius: 0.1
  - type: circle
    center: [41.5, 24.0]
    radius: 0.1
  - type: circle
    center: [42.0, 24.0]
    radius: 0.1
  - type: circle
    center: [42.5, 24.0]
    radius: 0.1
  - type: circle
    center: [43.0, 24.0]
    radius: 0.1
  - type: circle
    center: [43.5, 24.0]
    radius: 0.1
  - type: circle
    center: [44.0, 24.0]
    radius: 0.1
  - type: circle
    center: [44.5, 24.0]
    radius: 0.1
  - type: circle
    center: [45.0, 24.0]
    radius: 0.1
  - type: circle
    center: [45.5, 24.0]
    radius: 0.1
  - type: circle
    center: [46.0, 24.0]
    radius: 0.1
  - type: circle
    center: [46.5, 24.0]
    radius: 0.1
  - type: circle
    center: [47.0, 24.0]
    radius: 0.1
  - type: circle
    center: [47.5, 24.0]
    radius: 0.1
  - type: circle
    center: [48.0, 24.0]
    radius: 0.1
  - type: circle
    center: [48.5, 24.0]
    radius: 0.1
  - type: circle
    center: [49.0, 24.0]
    radius: 0.1
  - type: circle
    center: [49.5, 24.0]
    radius: 0.1
  - type: circle
    center: [50.0, 24.0]
    radius: 0.1
  - type: circle
    center: [50.5, 24.0]
    radius: 0.1
  - type: circle
    center: [51.0, 24.0]
    radius: 0.1
  - type: circle
    center: [51.5, 24.0]
    radius: 0.1
  - type: circle
    center: [52.0, 24.0]
    radius: 0.1
  - type: circle
    center: [52.5, 24.0]
    radius: 0.1
  - type: circle
    center: [53.0, 24.0]
    radius: 0.1
  - type: circle
    center: [53.5, 24.0]
    radius: 0.1
  - type: circle
    center: [54.0, 24.0]
    radius: 0.1
  - type: circle
    center: [54.5, 24.0]
    radius: 0.1
  - type: circle
    center: [55.0, 24.0]
    radius: 0.1
  - type: circle
    center: [55.5, 24.0]
    radius: 0.1
  - type: circle
    center: [56.0, 24.0]
    radius: 0.1
  - type: circle
    center: [56.5, 24.0]
    radius: 0.1
  - type: circle
    center: [57.0, 24.0]
    radius: 0.1
  - type: circle
    center: [57.5, 24.0]
    radius: 0.1
  - type: circle
    center: [58.0, 24.0]
    radius: 0.1
  - type: circle
    center: [58.5, 24.0]
    radius: 0.1
  - type: circle
    center: [59.0, 24.0]
    radius: 0.1
  - type: circle
    center: [59.5, 24.0]
    radius: 0.1
  - type: circle
    center: [60.0, 24.0]
    radius: 0.1
  - type: circle
    center: [60.5, 24.0]
    radius: 0.1
  - type: circle
    center: [61.0, 24.0]
    radius: 0.1
  - type: circle
    center: [61.5, 24.0]
    radius: 0.1
  - type: circle
    center: [62.0, 24.0]
    radius: 0.1
  - type: circle
    center: [62.5, 24.0]
    radius: 0.1
  - type: circle
    center: [63.0, 24.0]
    radius: 0.1
  - type: circle
    center: [63.5, 24.0]
    radius: 0.1
  - type: circle
    center: [64.0, 24.0]
    radius: 0.1
  - type: circle
    center: [64.5, 24.0]
    radius: 0.1
  - type: circle
    center: [65.0, 24.0]
    radius: 0.1
  - type: circle
    center: [65.5, 24.0]
    radius: 0.1
  - type: circle
    center: [66.0, 24.0]
    radius: 0.1
  - type: circle
    center: [66.5, 24.0]
    radius: 0.1
  - type: circle
    center: [67.0, 24.0]
    radius: 0.1
  - type: circle
    center: [67.5, 24.0]
    radius: 0.1
  - type: circle
    center: [68.0, 24.0]
    radius: 0.1
  - type: circle
    center: [68.5, 24.0]
    radius: 0.1
  - type: circle
    center: [69.0, 24.0]
    radius: 0.1
  - type: circle
    center: [69.5, 24.0]
    radius: 0.1
  - type: circle
    center: [20.0, 24.5]
    radius: 0.1
  - type: circle
    center: [20.5, 24.5]
    radius: 0.1
  - type: circle
    center: [21.0, 24.5]
    radius: 0.1
  - type: circle
    center: [21.5, 24.5]
    radius: 0.1
  - type: circle
    center: [22.0, 24.5]
    radius: 0.1
  - type: circle
    center: [22.5, 24.5]
    radius: 0.1
  - type: circle
    center: [23.0, 24.5]
    radius: 0.1
  - type: circle
    center: [23.5, 24.5]
    radius: 0.1
  - type: circle
    center: [24.0, 24.5]
    radius: 0.1
  - type: circle
    center: [24.5, 24.5]
    radius: 0.1
  - type: circle
    center: [25.0, 24.5]
    radius: 0.1
  - type: circle
    center: [25.5, 24.5]
    radius: 0.1
  - type: circle
    center: [26.0, 24.5]
    radius: 0.1
  - type: circle
    center: [26.5, 24.5]
    radius: 0.1
  - type: circle
    center: [27.0, 24.5]
    radius: 0.1
  - type: circle
    center: [27.5, 24.5]
    radius: 0.1
  - type: circle
    center: [28.0, 24.5]
    radius: 0.1
  - type: circle
    center: [28.5, 24.5]
    radius: 0.1
  - type: circle
    center: [29.0, 24.5]
    radius: 0.1
  - type: circle
    center: [29.5, 24.5]
    radius: 0.1
  - type: circle
    center: [30.0, 24.5]
    radius: 0.1
  - type: circle
    center: [30.5, 24.5]
    radius: 0.1
  - type: circle
    center: [31.0, 24.5]
    radius: 0.1
  - type: circle
    center: [31.5, 24.5]
    radius: 0.1
  - type: circle
    center: [32.0, 24.5]
    radius: 0.1
  - type: circle
    center: [32.5, 24.5]
    radius: 0.1
  - type: circle
    center: [33.0, 24.5]
    radius: 0.1
  - type: circle
    center: [33.5, 24.5]
    radius: 0.1
  - type: circle
    center: [34.0, 24.5]
    radius: 0.1
  - type: circle
    center: [34.5, 24.5]
    radius: 0.1
  - type: circle
    center: [35.0, 24.5]
    radius: 0.1
  - type: circle
    center: [35.5, 24.5]
    radius: 0.1
  - type: circle
    center: [36.0, 24.5]
    radius: 0.1
  - type: circle
    center: [36.5, 24.5]
    radius: 0.1
  - type: circle
    center: [37.0, 24.5]
    radius: 0.1
  - type: circle
    center: [37.5, 24.5]
    radius: 0.1
  - type: circle
    center: [38.0, 24.5]
    radius: 0.1
  - type: circle
    center: [38.5, 24.5]
    radius: 0.1
  - type: circle
    center: [39.0, 24.5]
    radius: 0.1
  - type: circle
    center: [39.5, 24.5]
    radius: 0.1
  - type: circle
    center: [40.0, 24.5]
    radius: 0.1
  - type: circle
    center: [40.5, 24.5]
    radius: 0.1
  - type: circle
    center: [41.0, 24.5]
    radius: 0.1
  - type: circle
    center: [41.5, 24.5]
    radius: 0.1
  - type: circle
    center: [42.0, 24.5]
    radius: 0.1
  - type: circle
    center: [42.5, 24.5]
    radius: 0.1
  - type: circle
    center: [43.0, 24.5]
    radius: 0.1
  - type: circle
    center: [43.5, 24.5]
    radius: 0.1
  - type: circle
    center: [44.0, 24.5]
    radius: 0.1
  - type: circle
    center: [44.5, 24.5]
    radius: 0.1
  - type: circle
    center: [45.0, 24.5]
    radius: 0.1
  - type: circle
    center: [45.5, 24.5]
    radius: 0.1
  - type: circle
    center: [46.0, 24.5]
    radius: 0.1
  - type: circle
    center: [46.5, 24.5]
    radius: 0.1
  - type: circle
    center: [47.0, 24.5]
    radius: 0.1
  - type: circle
    center: [47.5, 24.5]
    radius: 0.1
  - type: circle
    center: [48.0, 24.5]
    radius: 0.1
  - type: circle
    center: [48.5, 24.5]
    radius: 0.1
  - type: circle
    center: [49.0, 24.5]
    radius: 0.1
  - type: circle
    center: [49.5, 24.5]
    radius: 0.1
  - type: circle
    center: [50.0, 24.5]
    radius: 0.1
  - type: circle
    center: [50.5, 24.5]
    radius: 0.1
  - type: circle
    center: [51.0, 24.5]
    radius: 0.1
  - type: circle
    center: [51.5, 24.5]
    radius: 0.1
  - type: circle
    center: [52.0, 24.5]
    radius: 0.1
  - type: circle
    center: [52.5, 24.5]
    radius: 0.1
  - type: circle
    center: [53.0, 24.5]
    radius: 0.1
  - type: circle
    center: [53.5, 24.5]
    radius: 0.1
  - type: circle
    center: [54.0, 24.5]
    radius: 0.1
  - type: circle
    center: [54.5, 24.5]
    radius: 0.1
  - type: circle
    center: [55.0, 24.5]
    radius: 0.1
  - type: circle
    center: [55.5, 24.5]
    radius: 0.1
  - type: circle
    center: [56.0, 24.5]
    radius: 0.1
  - type: circle
    center: [56.5, 24.5]
    radius: 0.1
  - type: circle
    center: [57.0, 24.5]
    radius: 0.1
  - type: circle
    center: [57.5, 24.5]
    radius: 0.1
  - type: circle
    center: [58.0, 24.5]
    radius: 0.1
  - type: circle
    center: [58.5, 24.5]
    radius: 0.1
  - type: circle
    center: [59.0, 24.5]
    radius: 0.1
  - type: circle
    center: [59.5, 24.5]
    radius: 0.1
  - type: circle
    center: [60.0, 24.5]
    radius: 0.1
  - type: circle
    center: [60.5, 24.5]
    radius: 0.1
  - type: circle
    center: [61.0, 24.5]
    radius: 0.1
  - type: circle
    center: [61.5, 24.5]
    radius: 0.1
  - type: circle
    center: [62.0, 24.5]
    radius: 0.1
  - type: circle
    center: [62.5, 24.5]
    radius: 0.1
  - type: circle
    center: [63.0, 24.5]
    radius: 0.1
  - type: circle
    center: [63.5, 24.5]
    radius: 0.1
  - type: circle
    center: [64.0, 24.5]
    radius: 0.1
  - type: circle
    center: [64.5, 24.5]
    radius: 0.1
  - type: circle
    center: [65.0, 24.5]
    radius: 0.1
  - type: circle
    center: [65.5, 24.5]
    radius: 0.1
  - type: circle
    center: [66.0, 24.5]
    radius: 0.1
  - type: circle
    center: [66.5, 24.5]
    radius: 0.1
  - type: circle
    center: [67.0, 24.5]
    radius: 0.1
  - type: circle
    center: [67.5, 24.5]
    radius: 0.1
  - type: circle
    center: [68.0, 24.5]
    radius: 0.1
  - type: circle
    center: [68.5, 24.5]
    radius: 0.1
  - type: circle
    center: [69.0, 24.5]
    radius: 0.1
  - type: circle
    center: [69.5, 24.5]
    radius: 0.1
  - type: circle
    center: [20.0, 25.0]
    radius: 0.1
initial:
  x: 0.7
  y: 7.0
  theta_deg: 0.0
  joints_deg: {q1: 90.0, q5: 0.0}
controller: {law: law15, lambda: 0.1, q5_star_deg: 0.0, d0: 0.6, d_plus: 0.7}
bounds: {v: 0.9, omega: 1.0, q1dot: 1.4, q5dot: 2.0}
sensors:
  laser: {fov_deg: 360.0, resolution_deg: 0.5, max_range: 10.0, noise_std: 0.0}
simulation: {dt: 0.01, duration: 120.0}
