name: rec
states: [p]
events: []
transitions: []
initial: p
meta: &m {self: *m}
