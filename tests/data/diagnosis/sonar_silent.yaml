# The forward sonar fails silently: after the (unobservable) fault the vehicle cruises on
# and never reports an obstacle again — but a fault-free vehicle in open water cruises
# for ever too.  Not diagnosable: `des-auv diagnose` shows the two runs.
name: sonar_silent
states: [ok, near, failed]
events:
  - {id: cruise}
  - {id: obstacle}
  - {id: turn, controllable: true}
  - {id: sonar_fail, observable: false, reason: the fault; nothing reports it}
transitions:
  - [ok, cruise, ok]
  - [ok, obstacle, near]
  - [near, turn, ok]
  - [ok, sonar_fail, failed]
  - [failed, cruise, failed]
initial: ok
marked: [ok]
