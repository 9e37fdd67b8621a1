name: bad
states: [idle, busy]
events: [a, b]
transitions:
  - [idle, a, busy]
  - [busy, s99, idle]
initial: idle
marked: [idle]
