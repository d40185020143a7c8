alice: [0, 0, 0
bob: {x: 2000
  - eves: : :
