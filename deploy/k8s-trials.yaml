# A batch of trials as a Kubernetes Indexed Job: pod i (0-based, JOB_COMPLETION_INDEX) runs shard
# i + 1 of 8 and writes it to a shared volume; a merge afterwards gives the batch's statistics,
# the same bit for bit as one machine running it.
#
#   docker build -f deploy/Dockerfile -t registry.example/shoal:latest . && docker push …
#   kubectl apply -f deploy/k8s-trials.yaml -l step=shards
#   kubectl wait --for=condition=complete job/shoal-trials --timeout=1h
#   kubectl apply -f deploy/k8s-trials.yaml -l step=merge && kubectl logs -f job/shoal-merge
#
# Change the image, the claim, `completions`/`parallelism` and SHARDS (keep them equal) and the
# trial's arguments to suit.
apiVersion: batch/v1
kind: Job
metadata:
  name: shoal-trials
  labels: { app: shoal, step: shards }
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example/shoal:latest
          env:
            - name: SHARDS
              value: "8"
          # (The image is FROM scratch: a static shell comes from the busybox init container.)
          # Written to a temporary name first, so a shard cut short is never merged as whole.
          command: ["/tools/sh", "-c"]
          args:
            - >-
              K=$((JOB_COMPLETION_INDEX + 1));
              /shoal trials --preset paper --seeds 100000 --shard $K/$SHARDS --format jsonl
              > /out/shard-$K.jsonl.part && /tools/mv /out/shard-$K.jsonl.part /out/shard-$K.jsonl
          volumeMounts:
            - { name: out, mountPath: /out }
            - { name: tools, mountPath: /tools }
          resources:
            requests: { cpu: "2", memory: 256Mi }
      initContainers:
        - name: tools
          image: busybox:1.36-musl
          command: ["/bin/sh", "-c", "cp /bin/busybox /tools/ && ln -s busybox /tools/sh && ln -s busybox /tools/mv"]
          volumeMounts:
            - { name: tools, mountPath: /tools }
      volumes:
        - name: out
          persistentVolumeClaim: { claimName: shoal-trials }
        - name: tools
          emptyDir: {}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: shoal-merge
  labels: { app: shoal, step: merge }
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example/shoal:latest
          command: ["/tools/sh", "-c", "/shoal merge /out/shard-*.jsonl"]
          volumeMounts:
            - { name: out, mountPath: /out }
            - { name: tools, mountPath: /tools }
      initContainers:
        - name: tools
          image: busybox:1.36-musl
          command: ["/bin/sh", "-c", "cp /bin/busybox /tools/ && ln -s busybox /tools/sh"]
          volumeMounts:
            - { name: tools, mountPath: /tools }
      volumes:
        - name: out
          persistentVolumeClaim: { claimName: shoal-trials }
        - name: tools
          emptyDir: {}
