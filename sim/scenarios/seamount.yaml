name: seamount
description: "a seamount (heightmap) rising to 80 m depth on the path, above the vehicle at 100 m"
bounds: [-300, 1900, -600, 600]
seabed: {heightmap: {x0: 0, y0: -600, cell: 200, depths: [[250, 250, 250, 250, 250, 250, 250, 250, 250], [250, 250, 250, 250, 250, 250, 250, 250, 250], [250, 250, 250, 230, 200, 230, 250, 250, 250], [250, 250, 230, 160, 80, 160, 230, 250, 250], [250, 250, 250, 230, 200, 230, 250, 250, 250], [250, 250, 250, 250, 250, 250, 250, 250, 250], [250, 250, 250, 250, 250, 250, 250, 250, 250]]}}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1600, y: 0, depth: 100}
duration: 2200
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, visits: [S3], min_altitude: 10}
  unsupervised: {outcome: goal, visits: [S3], min_altitude: 10}
