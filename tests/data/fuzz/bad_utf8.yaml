name: latin
states: [café]
events: []
transitions: []
initial: café
