# A YAML alias bomb in the obstacles (9^8 obstacles).
name: alias_bomb_obstacles
scene:
  target: {center: [9.0, 7.04], facing_deg: 180.0, side: 0.5, desired_distance: 1.0}
  obstacles: &h
    - &a {type: circle, center: [3.5, 6.55], radius: 0.2}
    - &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]
    - &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]
    - &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]
    - &e [*d,*d,*d,*d,*d,*d,*d,*d,*d]
    - &f [*e,*e,*e,*e,*e,*e,*e,*e,*e]
    - &g [*f,*f,*f,*f,*f,*f,*f,*f,*f]
    - [*g,*g,*g,*g,*g,*g,*g,*g,*g]
