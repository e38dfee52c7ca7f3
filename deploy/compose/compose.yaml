# A local multi-replica setup (podman-compose or docker compose): Redis and three
# transmomo-server replicas sharing it, on host ports 50051-50053 (their Prometheus metrics on
# http://127.0.0.1:9464/metrics to 9466). Build the image first:
#   podman build --target runtime -t transmomo .
#   podman-compose -f deploy/compose/compose.yaml up
# then balance over the replicas from the host:
#   build/bin/transmomo --server 127.0.0.1:50051,127.0.0.1:50052,127.0.0.1:50053 health
services:
  redis:
    image: docker.io/library/redis:7.0-bookworm
    command: ["redis-server", "--appendonly", "yes", "--save", ""]
  replica1: &replica
    image: transmomo:latest
    depends_on: [redis]
    command: ["--listen", "0.0.0.0:50051", "--store", "redis:redis:6379",
              "--profile_cache_ttl_ms", "2000", "--metrics_port", "9464", "--insecure-no-auth"]
    ports: ["50051:50051", "9464:9464"]
  replica2:
    <<: *replica
    ports: ["50052:50051", "9465:9464"]
  replica3:
    <<: *replica
    ports: ["50053:50051", "9466:9464"]
