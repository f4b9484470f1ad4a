#!/usr/bin/env bash
# Emulated cluster nodes on this machine, for the cross-host tests
# (tests/support/NetnsCluster.h) and benchmarks: N network namespaces on a
# bridge, each with its own address, host name and sshd (a throwaway key
# made here), and this machine, the head node, on the bridge too. The
# namespaces share the file system, as nodes with a shared home do, so the
# build tree is at the same path on every host. Needs root (CAP_NET_ADMIN
# and CAP_SYS_ADMIN), ip (iproute2), sshd, ssh and ssh-keygen (openssh).
#
#   netns-cluster.sh check [PROGRAM...]   says why no cluster can be built here
#                                         (exit 1), or nothing (exit 0)
#   netns-cluster.sh up N [--subnet A.B.C] [--owner PID]
#                                         builds a cluster of N hosts (1-16) and
#                                         prints it as KEY=VALUE lines
#   netns-cluster.sh down ID              tears cluster ID down (idempotent)
#   netns-cluster.sh exec ID I CMD...     runs CMD in host I's namespace
#   netns-cluster.sh reap                 tears down clusters whose owner exited
#
# Cluster ID (0-63, the lowest free one) has the bridge aura<ID>br with the
# head's address A.B.C.1 (default subnet 10.79.<ID>.0/24), and host I the
# namespace aura<ID>h<I> with eth0 at A.B.C.(10+I); the head's end of its
# link is also named aura<ID>h<I> (shape it with tc there, and on eth0 in the
# namespace). `up` prints, and writes to /run/aura-netns/<ID>/env:
#   AURA_NETNS_ID, AURA_NETNS_HEAD (the head's address), AURA_NETNS_HOSTS
#   and AURA_NETNS_NAMESPACES (space-separated, host 1 first), and
#   AURA_NETNS_SSH, an ssh that logs in as root to the hosts with the key
#   (give it to mpirun as plm_rsh_agent, or put its folder first in PATH).
# `down` kills every process in the namespaces (sshd and what it started),
# then removes the namespaces, the links, the bridge and the state folder.
# A cluster whose owner (--owner, default the caller) has exited is torn
# down by the next `up` or `reap`, so a killed test leaves nothing behind.
set -euo pipefail

runs=/run/aura-netns

die() {
  echo "netns-cluster: $*" >&2
  exit 1
}

check() {
  [ "$(id -u)" -eq 0 ] || { echo "needs root (CAP_NET_ADMIN) for network namespaces"; return 1; }
  local p
  for p in ip unshare /usr/sbin/sshd ssh ssh-keygen "$@"; do
    command -v "$p" >/dev/null || { echo "$p not found (scripts/setup.sh installs it)"; return 1; }
  done
  local probe="aura-probe-$$"
  if ! ip netns add "$probe" 2>/dev/null; then
    echo "cannot create a network namespace (ip netns add: no CAP_NET_ADMIN/CAP_SYS_ADMIN?)"
    return 1
  fi
  ip netns del "$probe"
  if ! ip link add "aura-probe$$" type bridge 2>/dev/null; then
    echo "cannot create a bridge (ip link add type bridge)"
    return 1
  fi
  ip link del "aura-probe$$"
}

namespaces_of() { ip netns list | awk '{print $1}' | grep -E "^aura$1h[0-9]+$" || true; }

down() {
  local id=$1 ns pids i link
  [[ "$id" =~ ^[0-9]+$ ]] || die "down: bad cluster id \"$id\""
  for ns in $(namespaces_of "$id"); do
    # Everything started in the namespace: sshd and the sessions it ran.
    for i in $(seq 50); do
      pids=$(ip netns pids "$ns" 2>/dev/null || true)
      [ -n "$pids" ] || break
      kill -KILL $pids 2>/dev/null || true
      sleep 0.05
    done
    ip netns del "$ns" 2>/dev/null || true
  done
  # Sockets still closing keep a deleted namespace, and its link, alive for
  # minutes; deleting the head's end of each link frees the names now.
  for link in $(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -E "^aura${id}h[0-9]+$" || true); do
    ip link del "$link" 2>/dev/null || true
  done
  ip link del "aura${id}br" 2>/dev/null || true
  rm -rf "${runs:?}/$id"
}

reap() {
  local dir owner
  for dir in "$runs"/*/; do
    [ -f "$dir/owner" ] || continue
    owner=$(cat "$dir/owner")
    kill -0 "$owner" 2>/dev/null || down "$(basename "$dir")"
  done
}

# The lowest free id; mkdir is atomic, so two `up`s at once get two ids.
claim() {
  local id
  mkdir -p "$runs"
  for id in $(seq 0 63); do
    ip -o link show | grep -qE ": aura${id}(br|h[0-9]+)[@:]" && continue
    mkdir "$runs/$id" 2>/dev/null && { echo "$id"; return 0; }
  done
  die "up: no free cluster id (64 in use; netns-cluster.sh reap?)"
}

sshd_config() {
  local state=$1 address=$2 i=$3
  cat <<EOF
ListenAddress $address:22
HostKey $state/host_key
PidFile $state/sshd.$i.pid
AuthorizedKeysFile $state/authorized_keys
PermitRootLogin prohibit-password
PubkeyAuthentication yes
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
AcceptEnv AURA_TOKEN LP_NUM_THREADS
X11Forwarding no
PrintMotd no
PrintLastLog no
MaxStartups 64:30:128
MaxSessions 64
ClientAliveInterval 1
ClientAliveCountMax 3
EOF
}

ssh_config() {
  local state=$1
  cat <<EOF
Host *
  User root
  IdentityFile $state/id_ed25519
  IdentitiesOnly yes
  UserKnownHostsFile $state/known_hosts
  GlobalKnownHostsFile /dev/null
  StrictHostKeyChecking yes
  BatchMode yes
  ConnectTimeout 5
  LogLevel ERROR
  SendEnv AURA_TOKEN LP_NUM_THREADS
EOF
}

up() {
  local n=${1:-} subnet="" owner=$PPID
  [[ "$n" =~ ^[1-9][0-9]?$ ]] && ((n <= 16)) || die "up: the number of hosts must be 1-16 (got \"$n\")"
  shift
  while (($#)); do
    case $1 in
      --subnet) subnet=${2:?--subnet needs A.B.C}; shift 2 ;;
      --owner) owner=${2:?--owner needs a pid}; shift 2 ;;
      *) die "up: unknown option $1" ;;
    esac
  done
  local reason
  reason=$(check) || die "$reason"
  reap
  local id state br
  id=$(claim)
  state=$runs/$id
  br=aura${id}br
  [ -n "$subnet" ] || subnet=10.79.$id
  echo "$owner" > "$state/owner"
  trap 'down "$id"; die "up: building cluster $id failed"' ERR

  chmod 700 "$state"
  mkdir -p "$state/bin" /run/sshd
  ssh-keygen -q -t ed25519 -N '' -C aura-netns -f "$state/host_key"
  ssh-keygen -q -t ed25519 -N '' -C aura-netns -f "$state/id_ed25519"
  cp "$state/id_ed25519.pub" "$state/authorized_keys"
  ssh_config "$state" > "$state/ssh_config"
  # By its full path: the wrapper's folder may come first in PATH.
  printf '#!/bin/sh\nexec %s -F %s/ssh_config "$@"\n' "$(type -P ssh)" "$state" > "$state/bin/ssh"
  chmod 755 "$state/bin/ssh"

  ip link add "$br" type bridge
  ip addr add "$subnet.1/24" dev "$br"
  ip link set "$br" up
  local i ns address hosts="" names=""
  for i in $(seq "$n"); do
    ns=aura${id}h$i
    address=$subnet.$((10 + i))
    ip netns add "$ns"
    ip link add "$ns" type veth peer name "${ns}p"
    ip link set "${ns}p" netns "$ns"
    ip link set "$ns" master "$br" up
    ip -n "$ns" link set "${ns}p" name eth0
    ip -n "$ns" addr add "$address/24" dev eth0
    ip -n "$ns" link set lo up
    ip -n "$ns" link set eth0 up
    ip -n "$ns" route add default via "$subnet.1"
    sshd_config "$state" "$address" "$i" > "$state/sshd_config.$i"
    echo "$address $(cat "$state/host_key.pub")" >> "$state/known_hosts"
    # Its own host name too, as a node has (mpirun tells nodes apart by it).
    ip netns exec "$ns" unshare --uts sh -c \
      "hostname $ns && exec /usr/sbin/sshd -f $state/sshd_config.$i -E $state/sshd.$i.log"
    hosts+="${hosts:+ }$address"
    names+="${names:+ }$ns"
  done
  for address in $hosts; do
    for i in $(seq 100); do
      "$state/bin/ssh" "$address" true 2>/dev/null && break
      [ "$i" -lt 100 ] || false
      sleep 0.05
    done
  done
  trap - ERR
  cat > "$state/env" <<EOF
AURA_NETNS_ID=$id
AURA_NETNS_HEAD=$subnet.1
AURA_NETNS_HOSTS="$hosts"
AURA_NETNS_NAMESPACES="$names"
AURA_NETNS_SSH=$state/bin/ssh
EOF
  cat "$state/env"
}

command=${1:-}
shift || true
case $command in
  check) check "$@" ;;
  up) up "$@" ;;
  down) down "${1:?down needs a cluster id}" ;;
  reap) reap ;;
  exec)
    id=${1:?exec needs a cluster id}
    i=${2:?exec needs a host number}
    shift 2
    exec ip netns exec "aura${id}h$i" "$@"
    ;;
  *) die "usage: netns-cluster.sh check|up N|down ID|exec ID I CMD...|reap (see the header)" ;;
esac
