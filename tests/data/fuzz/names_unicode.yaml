name: ünïcode
states: ["Σ1", "0", "1.5", "true", "a b", "x#1", "-", "%c", "+o+", "é"]
events: ["Σ12", "0x01", "inf", "a b"]
transitions: [["Σ1", "Σ12", "0"], ["0", "0x01", "1.5"], ["1.5", "inf", "true"], ["true", "a b", "a b"]]
initial: "Σ1"
marked: ["a b", "é"]
