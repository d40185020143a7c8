{request: {alice: {x: 0, y: 0, z: 0}, bob: {x: 2000, y: 0, z: 0}, eves: [{x: 1000, y: 100, z: 0}], overrides: ["slot_s: 4"]}}
