# openapi-python-client's settings for `make client` (clients/python from clients/openapi.json).
project_name_override: motionmodel-client
package_name_override: motionmodel_client
# The binary bodies (BVH, GLB, FBX, GIF, PNG, zip): the generator reads only application/json and
# application/octet-stream, so each is read as octet-stream, i.e. kept as bytes.
content_type_overrides:
  application/x-bvh: application/octet-stream
  model/gltf-binary: application/octet-stream
  model/vnd.autodesk.fbx: application/octet-stream
  image/gif: application/octet-stream
  image/png: application/octet-stream
  application/zip: application/octet-stream
