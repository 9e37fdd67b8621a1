name: nothing
states: []
events: [a]
transitions: []
initial: null
