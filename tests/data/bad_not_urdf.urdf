<!DOCTYPE html>
<html>
  <head><title>Not a robot</title></head>
  <body><p>This is a web page saved with a .urdf name.</p></body>
</html>
