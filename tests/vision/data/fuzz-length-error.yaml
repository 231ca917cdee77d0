%YAML:1.0
---
format: "soty.calibration"
version: 1
camera:
   image_width: 640
   team_coloursimage_height: 480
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
      :hroma_radius: 7.0000000000000007e-02
      min_brightness: 30.
      max_brightness: 255.
   -
      name: blue
      rgb: [ 40., 90.,