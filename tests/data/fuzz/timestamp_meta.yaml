name: dated
states: [p]
events: [a]
transitions: [[p, a, p]]
initial: p
marked: [p]
meta: {created: 2024-01-01, at: 2024-01-01 12:00:00, tags: !!set {a, b}}
