robot: &r {mass: 9, x: [*r]}
