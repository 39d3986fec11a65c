// The Whitted benchmark for POV-Ray 3.7, the same scene as scenes/16_whitted.toml (see that file and
// docs/performance.md). POV-Ray is left-handed: every z here is minus illum's z. Its camera
// `angle` is the horizontal field of view: 2 atan(tan(45°/2) · 640/480) = 57.822°. Its `phong`
// highlight with `phong_size` is the lecture's k_s (r·v)^α; `ambient` multiplies the pigment by
// the global ambient light; `diffuse 1` with the pigment k_d is k_d (l·n). Spotlight: radius =
// falloff = the 25° cut-off, tightness = the exponent 8. Render:
//   povray +Iwhitted.pov +Owhitted-pov.png +W640 +H480 -A +WT2 -D +FN

#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 5 ambient_light rgb 0.1 }
background { rgb <0.05, 0.05, 0.1> }

camera {
  location <0, 2.2, -7>
  look_at <0, 0.8, 0>
  right x * 640 / 480
  angle 57.822
}

light_source { <-4, 6, -4> color rgb 0.7 }
light_source {
  <3, 6, -3> color rgb 0.8
  spotlight point_at <3 - 1.5, 0, -3 + 3.5>
  radius 25 falloff 25 tightness 8
}

plane {
  y, 0
  pigment { checker color rgb 0.8 color rgb 0.1 scale 1.5 translate <0, 0.75, 0> }
  finish { ambient 1 diffuse 1 phong 0 }
  clipped_by { box { <-6, -1, -6>, <6, 1, 6> } }
}

sphere {
  <-1.6, 1, 0>, 1
  pigment { rgb 0.02 }
  finish { ambient 1 diffuse 1 phong 0.8 phong_size 100 reflection { 0.85 } }
}

sphere {
  <0.6, 0.8, -1.6>, 0.8
  pigment { rgbf <1, 1, 1, 0.9> }
  finish { ambient 0 diffuse 0 phong 0.8 phong_size 200 reflection { 0.1 } }
  interior { ior 1.5 }
}

sphere {
  <2, 1, 1>, 1
  pigment { rgb <0.8, 0.2, 0.2> }
  finish { ambient 0.25 diffuse 1 phong 0.6 phong_size 40 }
}
