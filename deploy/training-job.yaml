# Data-parallel training on Kubernetes: an indexed Job of WORLD_SIZE pods plus a headless
# Service that gives pod 0 a stable DNS name for the c10d rendezvous (TCPStore on rank 0).
# Each pod's rank is its completion index. The data and the run folder live on a shared
# ReadWriteMany volume so that --resume works for the whole group.
# Apply: kubectl apply -f deploy/training-job.yaml (change WORLD_SIZE with completions and
# parallelism together). Image: the Dockerfile's "training" stage.
apiVersion: v1
kind: Service
metadata:
  name: transmomo-train
  labels: {app: transmomo-train}
spec:
  clusterIP: None            # headless: pod DNS names transmomo-train-<index>.transmomo-train
  selector:
    job-name: transmomo-train
  ports:
    - name: c10d
      port: 29500
      targetPort: 29500
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: transmomo-train-data
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: transmomo-train
spec:
  completionMode: Indexed
  completions: 2
  parallelism: 2
  backoffLimit: 0            # a failed rank fails the job (the others stop on their timeout)
  template:
    metadata:
      labels: {app: transmomo-train}
    spec:
      subdomain: transmomo-train
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: trainer
          image: transmomo-training:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              export RANK="$JOB_COMPLETION_INDEX";
              exec transmomo-train
              --data /data/mocap/cmu_daz_przestr,/data/mocap/cmu_daz_salsa_beemsoft,/data/mocap/cmu_iclone_ccrig,/data/mocap/cmu_fairmotion
              --out /data/runs/k8s --steps 20000 --lr_step 5000 --batch 32 --threads 2 --seed 1 --resume
          env:
            - name: MASTER_ADDR
              value: transmomo-train-0.transmomo-train
            - name: MASTER_PORT
              value: "29500"
            - name: WORLD_SIZE
              value: "2"
            - name: TRANSMOMO_DIST_TIMEOUT_S
              value: "300"
            - name: OMP_NUM_THREADS
              value: "2"
          ports:
            - containerPort: 29500
              name: c10d
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "2", memory: 8Gi}
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: transmomo-train-data
