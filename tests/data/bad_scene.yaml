# A scene whose start lies inside its only obstacle (docs/cli.md shows the error).
bounds: [0, 1000, -100, 100]
seabed: {flat: 200}
obstacles:
  - {box: [0, 100, -50, 50], top: 20}
start: {x: 50, y: 0, depth: 100, heading: 90}
goal: {x: 900, y: 0, depth: 100}
