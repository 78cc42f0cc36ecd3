# The shared volume of the render and merge Jobs: every pod of the render Job writes its part
# to it, so it must be mountable by many nodes at once (ReadWriteMany: NFS, CephFS, a cloud
# file store). Size it for the parts: about 28 bytes per pixel each (7 channels of 32 bits,
# less with ZIP compression), 16 parts of a 4K image about 3.7 GB at most.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: raytracer-render
spec:
  accessModes:
    - ReadWriteMany
  resources:
    requests:
      storage: 8Gi
