design: []
