design: [0,0.2,1,0.3,0.4]
elements: 5