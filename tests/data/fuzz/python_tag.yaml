name: evil
states: [p]
events: []
transitions: []
initial: p
meta: !!python/object/apply:os.system ["echo hacked"]
