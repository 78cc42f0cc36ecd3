//! The window's keys and mouse, as `raytracer view --help` lists them.

/// The bindings, one a line.
pub const HELP: &str = "\
Keys and mouse (any change of the camera restarts the accumulation):
  left drag              orbit around the point looked at
  right drag, shift+drag look around from the eye
  wheel                  move towards or away from the point looked at
  W A S D                fly forward, left, back, right (with shift: five times as far)
  Q E                    fly down, up
  [ ]                    narrower, wider field of view
  R                      back to the scene file's camera
  Space                  pause or resume the accumulation (a move while paused waits too)
  P                      save the image: BASE.png (8-bit sRGB) and BASE.exr (linear)
  C                      write the camera as a scene snippet: BASE.camera.cfg (also printed)
  N                      show the image denoised or not (cargo feature `denoise`; also done
                         when the accumulation pauses)
  H                      print these keys
  Esc                    quit
BASE is -o's path without its extension, else the scene file's name in the current directory.
Resizing the window renders at its new size. Saving the scene file, or any file it includes,
reloads it; a broken scene keeps the last image and shows why.";
