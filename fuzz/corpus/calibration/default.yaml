%YAML:1.0
---
format: "soty.calibration"
version: 1
camera:
   image_width: 640
   image_height: 480
   fx: 7.4472727272723159e+02
   fy: 7.4472727272723159e+02
   cx: 3.1950000000000000e+02
   cy: 2.3950000000000000e+02
   dist_coeffs: [ 0., 0., 0., 0., 0. ]
   rotation: [ 1., 0., 0., 0., -1., 0., 0., 0., -1. ]
   translation: [ 0., 0., 2. ]
   ground_homography: [ 2.6855468750001479e-03, 0.,
       -8.5803222656254730e-01, 0., -2.6855468750001479e-03,
       6.4318847656253542e-01, 0., 0., 1. ]
field:
   name: mirosot96
   length: 1.3000000000000000e+00
   width: 9.0000000000000002e-01
   goal_width: 4.0000000000000002e-01
   goal_depth: 1.4999999999999999e-01
   corner: 7.0000000000000007e-02
   wall_thickness: 2.5000000000000001e-02
   centre_circle_radius: 2.0000000000000001e-01
classes:
   -
      name: orange
      rgb: [ 255., 120., 20. ]
      chroma_radius: 7.0000000000000007e-02
      min_brightness: 30.
      max_brightness: 255.
   -
      name: blue
      rgb: [ 40., 90., 235. ]
      chroma_radius: 7.0000000000000007e-02
      min_brightness: 30.
      max_brightness: 255.
   -
      name: yellow
      rgb: [ 235., 215., 30. ]
      chroma_radius: 7.0000000000000007e-02
      min_brightness: 30.
      max_brightness: 255.
   -
      name: green
      rgb: [ 40., 200., 60. ]
      chroma_radius: 7.0000000000000007e-02
      min_brightness: 30.
      max_brightness: 255.
   -
      name: pink
      rgb: [ 240., 60., 180. ]
      chroma_radius: 7.0000000000000007e-02
      min_brightness: 30.
      max_brightness: 255.
   -
      name: cyan
      rgb: [ 30., 200., 210. ]
      chroma_radius: 7.0000000000000007e-02
      min_brightness: 30.
      max_brightness: 255.
layout:
   team_offset: [ -1.7999999999999999e-02, 1.7999999999999999e-02 ]
   id_offset: [ 1.7999999999999999e-02, -1.7999999999999999e-02 ]
   patch_size: 2.9999999999999999e-02
   robot_size: 7.4999999999999997e-02
   robot_height: 7.4999999999999997e-02
   ball_radius: 2.1350000000000001e-02
   team_colours: [ blue, yellow ]
   id_colours: [ green, pink, cyan ]
   ball_colour: orange
robots:
   - { team:0, id:0 }
   - { team:1, id:0 }
team_names: [ R, O ]
team_sides: [ -1., 1. ]
