# The same silent sonar fault, with a watchdog: a failed sonar misses its echo and the
# watchdog reports `no_echo`, which a healthy sonar never does.  Diagnosable.
name: sonar_watchdog
states: [ok, near, failed, missed]
events:
  - {id: cruise}
  - {id: obstacle}
  - {id: turn, controllable: true}
  - {id: no_echo}
  - {id: sonar_fail, observable: false, reason: the fault; nothing reports it}
transitions:
  - [ok, cruise, ok]
  - [ok, obstacle, near]
  - [near, turn, ok]
  - [ok, sonar_fail, failed]
  - [failed, cruise, missed]
  - [missed, no_echo, failed]
initial: ok
marked: [ok]
