# The merge of raytracer-still's parts into one image, on the same shared volume. Kubernetes
# Jobs cannot depend on one another: apply this once the render Job is complete
# (`kubectl wait --for=condition=complete job/raytracer-still`). `raytracer merge` refuses
# parts of other renders, overlapping parts and an incomplete cover, naming the part.
apiVersion: batch/v1
kind: Job
metadata:
  name: raytracer-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: raytracer:latest
          command:
            - /bin/sh
            - -c
            - exec raytracer merge /render/still-*.partial.exr -o /render/still.png
          volumeMounts:
            - name: render
              mountPath: /render
      volumes:
        - name: render
          persistentVolumeClaim:
            claimName: raytracer-render
