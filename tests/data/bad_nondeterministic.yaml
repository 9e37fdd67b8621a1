name: bad
states: [idle, busy]
events: [a, b]
transitions:
  - [idle, a, busy]
  - [idle, a, idle]
initial: idle
