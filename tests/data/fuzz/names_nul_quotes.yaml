name: "a\"b"
states: ["p\0q", "r\"s", "t\\u", "<&>", "\t tab"]
events: ["e\0", {id: "f\"", controllable: true}]
transitions: [["p\0q", "e\0", "r\"s"], ["r\"s", "f\"", "p\0q"]]
initial: "p\0q"
marked: ["r\"s"]
